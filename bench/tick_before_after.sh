#!/usr/bin/env bash
# The controller tick before and after a change, measured side by side (issue 16): builds
# bench/bench_control.cpp twice with the project's Release flags, once from commit BEFORE
# (its headers and its bench source, from `git archive`) and once from the working tree,
# then runs the two programs in alternating rounds, so both see the same machine load.
# Prints a Markdown table: per benchmark the median ns per delta of each, its ratio to the
# same program's BM_SinCosBaseline<64> of the same round (the machines are noisy: compare
# ratios), and after / before.
#
# Usage: bench/tick_before_after.sh [BEFORE (default 7b9505b)] [ROUNDS (default 3)]
# Environment: CXX (c++), CXXFLAGS (extra flags, e.g. -march=native), FILTER (a
#   --benchmark_filter regex; default every BM_Tick, BM_Field and BM_TrajectorySample and
#   the baseline), REPS (repetitions per round, 5), OUT (directory for the JSON, a temp dir).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
before="${1:-7b9505b}"
rounds="${2:-3}"
cxx="${CXX:-c++}"
reps="${REPS:-5}"
filter="${FILTER:-BM_SinCosBaseline<64>|BM_Tick|BM_Field|BM_TrajectorySample}"
out="${OUT:-$(mktemp -d)}"
mkdir -p "$out/before"
git -C "$root" archive "$before" include bench/bench_control.cpp | tar -x -C "$out/before"

build() {  # <tree> <binary>
  # shellcheck disable=SC2086
  "$cxx" -I"$1/include" -isystem /usr/include/eigen3 -O3 -DNDEBUG -std=c++17 ${CXXFLAGS:-} \
    "$1/bench/bench_control.cpp" -o "$2" -lbenchmark_main -lbenchmark -pthread
}
build "$out/before" "$out/bench_before" &
build "$root" "$out/bench_after"
wait

for r in $(seq 1 "$rounds"); do
  for which in before after; do
    "$out/bench_$which" --benchmark_filter="$filter" --benchmark_repetitions="$reps" \
      --benchmark_report_aggregates_only=true --benchmark_format=json \
      > "$out/$which.$r.json"
  done
done

python3 - "$out" "$rounds" "$before" <<'EOF'
import json, statistics, sys
out, rounds, before = sys.argv[1], int(sys.argv[2]), sys.argv[3]
BASE = "BM_SinCosBaseline<64>"
def load(which):
    runs = []  # per round: {name: median ns per delta}
    for r in range(1, rounds + 1):
        with open(f"{out}/{which}.{r}.json") as f:
            data = json.load(f)
        runs.append({b["run_name"]: b["ns_per_delta"] if "ns_per_delta" in b else b["cpu_time"]
                     for b in data["benchmarks"] if b.get("aggregate_name") == "median"})
    return runs
b, a = load("before"), load("after")
names = [n for n in a[0]] + [n for n in b[0] if n not in a[0]]
def med(runs, n):
    v = [r[n] for r in runs if n in r]
    return statistics.median(v) if v else None
def ratio(runs, n):  # median over rounds of (n / baseline of the same round)
    v = [r[n] / r[BASE] for r in runs if n in r]
    return statistics.median(v) if v else None
print(f"before: {before}; after: working tree; {rounds} alternating rounds, medians of "
      f"medians (CPU time)\n")
print("| benchmark | before ns/delta | after ns/delta | before / sincos | after / sincos "
      "| after / before |")
print("|---|---|---|---|---|---|")
fmt = lambda x, d: "—" if x is None else f"{x:.{d}f}"
for n in names:
    rb, ra = ratio(b, n), ratio(a, n)
    ab = None if rb is None or ra is None else ra / rb
    print(f"| `{n}` | {fmt(med(b, n), 2)} | {fmt(med(a, n), 2)} | {fmt(rb, 3)} | {fmt(ra, 3)} "
          f"| {fmt(ab, 2)} |")
print("\n(BM_TrajectorySample: ns per sample, not per delta.)")
EOF
echo "JSON in $out" >&2
