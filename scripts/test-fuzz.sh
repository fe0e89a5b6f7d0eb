#!/usr/bin/env bash
# Builds the libFuzzer targets (preset fuzz: clang-14, tests/fuzz only) and
# runs each for a bounded time on its seed corpus (tests/fuzz/corpus/<target>).
# Any crash, leak, timeout or sanitizer report fails the script; the finding
# is kept in build/fuzz/findings/<target>/ for reproduction
# (build/fuzz/tests/fuzz/<target> FILE).
# Usage: test-fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (default 10 s, every target)
#        OVICUT_FUZZ_SECONDS sets the default too.
# Prints one line per target: executions per second and coverage (cov:, ft:)
# from -print_final_stats=1 (docs/fuzzing.md records them).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-${OVICUT_FUZZ_SECONDS:-10}}
shift || true
bash scripts/setup.sh test
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j"$(nproc)"

bin=build/fuzz/tests/fuzz
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi
failed=()
printf '%-22s %10s %8s %8s %8s\n' target execs exec/s cov ft
for t in "${targets[@]}"; do
  [ -x "$bin/$t" ] || { echo "test-fuzz: no target $t" >&2; exit 2; }
  work=build/fuzz/corpus/$t findings=build/fuzz/findings/$t log=build/fuzz/$t.log
  mkdir -p "$work" "$findings"
  # New inputs go to the work folder, never into the checked-in seeds.
  if ! "$bin/$t" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=1024 -max_len=32768 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1; then
    failed+=("$t")
  fi
  if grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|SUMMARY: ' "$log"; then
    [[ " ${failed[*]} " == *" $t "* ]] || failed+=("$t")
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  printf '%-22s %10s %8s %8s %8s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}"
done
if [ ${#failed[@]} -gt 0 ]; then
  for t in "${failed[@]}"; do
    echo "test-fuzz: FINDING in $t (log build/fuzz/$t.log, input in build/fuzz/findings/$t/):" >&2
    grep -E -m3 'ERROR:|runtime error:|SUMMARY:|deadly signal' "build/fuzz/$t.log" >&2 || true
  done
  exit 1
fi
echo "test-fuzz: ${#targets[@]} targets, ${seconds} s each, no findings"
