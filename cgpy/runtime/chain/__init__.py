"""RetroArch shader chains: ``spec`` describes one as plain data (what a preset says); the
runner draws one the way RetroArch's Cg driver and GL driver do, on either backend."""
