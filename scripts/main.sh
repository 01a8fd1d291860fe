#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs examples/translate — the simulated
# 8x8 hex array carrying a cuboid to a goal pose with pose feedback. Results go to out/translate.
# Extra arguments are passed to the program (e.g. --seed 7).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DELTAARRAY_BUILD_DIR:-$root/build}/release"

"$root/scripts/install-deps.sh"
# Examples on explicitly: the test command's Release build shares this folder and turns them off.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDELTAARRAY_BUILD_EXAMPLES=ON > /dev/null
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target translate
"$build/examples/translate" --out "$root/out/translate" "$@"
