#!/usr/bin/env bash
# Fetches the public CgFX effects cgpy is measured on (docs/cgfx.md lists each source: repository,
# commit, path, licence) into a cache folder, never into the repository: $CGPY_EFFECTS, or
# ~/.cache/cgpy/effects, one folder per repository (owner+name).  Each is pinned to a commit.
# With $CGPY_MIRRORS set to a folder of bare mirrors (owner+name/repo), they are read there
# and nothing is downloaded.  tests/test_public_effects.py skips, saying so, without them.
set -euo pipefail
dest="${CGPY_EFFECTS:-$HOME/.cache/cgpy/effects}"
# repository  commit  folder (its .cgfx and .cgh files are taken)
SOURCES="
orekamenpe/maya-shaders 29aebc2464d5f14fd8dca80f8015223b6d200d59 .
tody411/MayaCGFX 05c82d50cfadcd6f5fc77f74b0daa957620bd051 LitSphere/cgfx
tody411/MayaCGFX 05c82d50cfadcd6f5fc77f74b0daa957620bd051 XToon/cgfx
callumhay/biffbamblammogame 228d5e12b0271e795edd4d55975e8025f0033005 resources/shaders
"
fetch() {  # repository commit -> a git dir holding the commit
  local repo=$1 commit=$2 key=${1/\//+}
  local mirror="${CGPY_MIRRORS:-}/$key/repo"
  for git_dir in "$mirror/.git" "$mirror"; do
    if [ -n "${CGPY_MIRRORS:-}" ] && git --git-dir="$git_dir" cat-file -e "$commit^{commit}" 2>/dev/null; then
      echo "$git_dir"; return
    fi
  done
  local work="$dest/.git-$key"
  if ! git --git-dir="$work" cat-file -e "$commit^{commit}" 2>/dev/null; then
    git init -q --bare "$work"
    git --git-dir="$work" fetch -q --depth 1 "https://github.com/$repo" "$commit"
  fi
  echo "$work"
}
echo "$SOURCES" | while read -r repo commit folder; do
  [ -n "$repo" ] || continue
  git_dir=$(fetch "$repo" "$commit")
  out="$dest/${repo/\//+}"
  mkdir -p "$out"
  git --git-dir="$git_dir" ls-tree -r --name-only "$commit" -- "$folder" \
    | grep -E '\.(cgfx|cgh)$' \
    | while read -r path; do
        mkdir -p "$out/$(dirname "$path")"
        git --git-dir="$git_dir" show "$commit:$path" > "$out/$path"
      done
done
echo "public effects: $(find "$dest" -name '*.cgfx' | wc -l) .cgfx files in $dest"
