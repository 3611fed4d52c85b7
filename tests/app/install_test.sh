#!/usr/bin/env bash
# The installed game runs from its prefix alone: `cmake --install` into a temporary prefix, move the
# prefix elsewhere (the media are found relative to the executable, not where the build put them),
# then the installed crumple names its installed default car and runs a headless race.
set -euo pipefail
build_dir="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/first" >"$work/install.log"
mv "$work/first" "$work/moved"
help="$("$work/moved/bin/crumple" --help)"
grep -qF "(default: $work/moved/share/crumple/media/car.glb)" <<<"$help" ||
  { echo "install_test: --help does not name the installed car:"; grep -- '--car PATH' <<<"$help"; exit 1; }
(cd "$work" && "$work/moved/bin/crumple" --headless --frames 10 --report "$work/r.json")
grep -q '"frames": *10' "$work/r.json" || { echo "install_test: the report does not say 10 frames"; exit 1; }
echo "install_test: the installed game ran from $work/moved"
