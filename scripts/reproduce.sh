#!/usr/bin/env bash
# The paper's experiments at full size, one after another, each timed: the gait study
# (Sec. IV), the learned gait (Sec. V), attractor accuracy with the learned inverse models
# (Sec. VI, also with footprint activation) and hybrid walls (Sec. VI-B); then pose control
# (beyond the paper). Results go to out/<example>/, the wall time of each to
# out/reproduce-times.txt. Extra arguments (e.g. --seed 2) go to the seeded experiments;
# gait_comparison draws nothing at random and takes no --seed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DELTAARRAY_BUILD_DIR:-$root/build}/release"
programs=(gait_comparison learn_gait attractor_accuracy hybrid_walls pose_control)

"$root/scripts/install-deps.sh"
# Examples on explicitly: the test command's Release build shares this folder and turns them off.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDELTAARRAY_BUILD_EXAMPLES=ON > /dev/null
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target "${programs[@]}"

times="$root/out/reproduce-times.txt"
mkdir -p "$root/out"
echo "# wall seconds per experiment, $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)" > "$times"
total=0
for p in "${programs[@]}"; do
  start=$(date +%s)
  if [ "$p" = gait_comparison ]; then
    "$build/examples/$p" --out "$root/out/$p"
  else
    "$build/examples/$p" --out "$root/out/$p" "$@"
  fi
  seconds=$(( $(date +%s) - start ))
  total=$(( total + seconds ))
  echo "$p $seconds" | tee -a "$times"
done
echo "total $total" | tee -a "$times"
