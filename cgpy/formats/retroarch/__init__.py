"""RetroArch's shader presets: ``preset`` reads a ``.cgp`` into a ``ChainSpec``
(``cgpy.runtime.chain.spec``); ``config`` is RetroArch's config-file syntax under it."""
