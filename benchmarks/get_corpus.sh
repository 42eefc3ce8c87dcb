#!/usr/bin/env bash
# Fetches libretro's common-shaders (the fuzzing harness's larger seed corpus) into a cache
# folder, never into the repository: $CGPY_COMMON_SHADERS, or ~/.cache/cgpy/common-shaders.
# The toolkit examples come with the Cg Toolkit's docs package (.ci/install).
set -euo pipefail
dest="${CGPY_COMMON_SHADERS:-$HOME/.cache/cgpy/common-shaders}"
if [ -d "$dest/.git" ]; then
  git -C "$dest" pull --ff-only --depth 1
else
  mkdir -p "$(dirname "$dest")"
  git clone --depth 1 https://github.com/libretro/common-shaders "$dest"
fi
echo "common-shaders: $(find "$dest" -name '*.cg' | wc -l) .cg files in $dest"
