#!/usr/bin/env bash
# The plan benchmark (docs/benchmarks.md "cut plan"): installs the
# benchmark-only packages (PCL, hyperfine, time), builds in build/bench,
# writes dense simulated scan folders (25 x 200,000 and 25 x 1,000,000 points
# per carcass; kept between runs), then prints
#   - the stage table: ovicut, PCL 1.13 and the streaming bound (bench_plan),
#   - the whole `ovicut plan` command with process start (hyperfine),
#   - the peak RSS of `ovicut plan` per carcass (/usr/bin/time), and the
#     memory of the pipeline carcass after carcass in one process.
# Usage: scripts/bench-plan.sh [CARCASSES_200K [CARCASSES_1M]]   (default 5 2)
# Environment: BENCH_DATA (default build/bench/plan-data), RUNS (hyperfine runs, 20).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
n200=${1:-5}
n1m=${2:-2}
runs=${RUNS:-20}
data=${BENCH_DATA:-$root/build/bench/plan-data}
build=$root/build/bench

bash scripts/setup.sh bench

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target ovicut bench_plan bench_plan_gen
ovicut=$build/app/ovicut
bp=$build/tests/bench_plan

# Scan folders. 1,000,000 points per scan exceed the shipped capacity
# (300,000): a copy of the shipped configuration with a larger one.
mkdir -p "$data"
cfg1m=$data/cell.1m.toml
sed 's/^max_points_per_scan = .*/max_points_per_scan = 1000000/' config/cell.sim.toml >"$cfg1m"
"$bp/bench_plan_gen" --out "$data/200k" --points 200000 --carcasses "$n200"
"$bp/bench_plan_gen" --out "$data/1m" --points 1000000 --carcasses "$n1m" --config "$cfg1m"
dirs200=()
for k in $(seq 1 "$n200"); do dirs200+=("$data/200k/c$k"); done
dirs1m=()
for k in $(seq 1 "$n1m"); do dirs1m+=("$data/1m/c$k"); done

echo
echo "# machine: $(nproc) cores, $(uptime)"
echo
echo "# 25 x 200,000 points (shipped configuration)"
"$bp/bench_plan" --calib "$data/200k/calib.json" --reps 7 "${dirs200[@]}" || echo "(bench_plan exit $?)"
echo
echo "# 25 x 1,000,000 points ($cfg1m)"
"$bp/bench_plan" --calib "$data/1m/calib.json" --config "$cfg1m" --reps 3 "${dirs1m[@]}" || echo "(bench_plan exit $?)"

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo
echo "# ovicut plan, whole command with process start (hyperfine, page cache warm)"
echo "# machine: $(uptime)"
# (User and System are the CPU time of all threads: the figure to use on a loaded machine.)
hyperfine -N -i --style basic --warmup 3 --runs "$runs" \
  "$ovicut plan --scans $data/200k/c1 --calib $data/200k/calib.json --out $out/plan.json"
hyperfine -N -i --style basic --warmup 1 --runs $((runs / 4 > 3 ? runs / 4 : 3)) \
  "$ovicut plan --config $cfg1m --scans $data/1m/c1 --calib $data/1m/calib.json --out $out/plan.json"

echo
echo "# ovicut plan per carcass: exit status, wall, peak RSS (/usr/bin/time)"
echo
echo "| scans | carcass | exit | plan_time_ms (plan.json) | wall s | max RSS MB |"
echo "| --- | --- | --- | --- | --- | --- |"
run_one() {
  local label=$1 dir=$2
  shift 2
  local rc=0
  /usr/bin/time -f "%e %M" -o "$out/time" "$ovicut" plan "$@" --scans "$dir" --out "$out/p.json" \
    2>"$out/err" || rc=$?
  read -r wall kb <"$out/time" || true
  local pt="-"
  [ -f "$out/p.json" ] && pt=$(grep -o '"plan_time_ms": *[0-9.]*' "$out/p.json" | grep -o '[0-9.]*$' || echo "-")
  [ "$rc" = 0 ] || pt="refused: $(tail -1 "$out/err")"
  rm -f "$out/p.json"
  printf '| %s | %s | %s | %s | %s | %.1f |\n' "$label" "$(basename "$dir")" "$rc" "$pt" "$wall" "$(echo "$kb / 1024" | bc -l)"
}
for d in "${dirs200[@]}"; do run_one "25 x 200k" "$d" --calib "$data/200k/calib.json"; done
for d in "${dirs1m[@]}"; do run_one "25 x 1M" "$d" --calib "$data/1m/calib.json" --config "$cfg1m"; done
