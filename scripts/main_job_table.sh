#!/usr/bin/env bash
# The main job's table in docs/results.md, from runs: `translate --seed N` for seeds 1-10 with
# each policy variant below, all cores busy. Each run's full output goes to out/main_job/; its
# summary.json is committed as docs/data/main_job/<variant>/seed_<N>.json, and the table in
# docs/results.md is rewritten from those files (tests/docs/docs_tables.cpp). The test command
# checks the table against the committed files (ctest docs.tables), so after a change that
# moves the main job's results, run this and commit docs/data/main_job and docs/results.md.
# Extra arguments go to every run (e.g. --engine ...).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DELTAARRAY_BUILD_DIR:-$root/build}/release"
seeds=(1 2 3 4 5 6 7 8 9 10)
# <variant directory> <translate's flags>; the table's rows, in this order.
variants=(
  "pose|--policy pose"
  "pose_no_hold|--policy pose --hold off"
  "pose_defects|--policy pose --defects"
  "pose_defects_no_hold|--policy pose --defects --hold off"
  "feedback|--policy feedback"
  "attractor|--policy attractor"
  "attractor_footprint|--policy attractor --footprint on"
  "attractor_footprint_defects|--policy attractor --footprint on --defects"
)

"$root/scripts/install-deps.sh"
# Examples on explicitly: the test command's Release build shares this folder and turns them off.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDELTAARRAY_BUILD_EXAMPLES=ON > /dev/null
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target translate docs_tables

data="$root/docs/data/main_job"
rm -rf "$data" "$root/out/main_job"
mkdir -p "$data"
echo "# variant command line (written by scripts/main_job_table.sh)" > "$data/variants.txt"
jobs=()
for v in "${variants[@]}"; do
  name="${v%%|*}"
  flags="${v#*|}"
  echo "$name translate $flags --seed 1-10" >> "$data/variants.txt"
  mkdir -p "$data/$name"
  for s in "${seeds[@]}"; do
    jobs+=("$name|$flags --seed $s|$s")
  done
done
run() {
  local name="${1%%|*}" rest="${1#*|}"
  local flags="${rest%|*}" seed="${rest##*|}"
  local out="$root/out/main_job/$name/seed_$seed"
  # shellcheck disable=SC2086 # the flags are words
  "$build/examples/translate" $flags --out "$out" "${@:2}" > "$out.log" 2>&1 ||
    { echo "main_job_table: translate $flags failed (exit $?); see $out.log" >&2; return 1; }
  cp "$out/summary.json" "$root/docs/data/main_job/$name/seed_$seed.json"
  echo "  $name seed $seed: $(grep "final error" "$out.log" | tail -n 1)" >&2
}
export -f run
export root build
mkdir -p "$root/out/main_job"
for v in "${variants[@]}"; do mkdir -p "$root/out/main_job/${v%%|*}"; done
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-$(nproc)}" -I{} bash -c 'run "$@"' _ {} "$@"
"$build/tests/docs/docs_tables" --write "$root/docs"
