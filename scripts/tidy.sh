#!/usr/bin/env bash
# clang-tidy (Debian's clang-tidy 14, the repo's .clang-tidy) over the given
# files, or over every source of the layers when none are given. Not part of
# CI: a whole-tree run takes as long as a build. Needs build/default's
# compile_commands.json (cmake --preset default). Exit 1 on any finding.
# Usage: scripts/tidy.sh [FILE...]
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-tidy >/dev/null || { echo "tidy: clang-tidy not installed (apt-get install clang-tidy)" >&2; exit 2; }
[ -f build/default/compile_commands.json ] || { echo "tidy: run cmake --preset default first" >&2; exit 2; }
if [ $# -eq 0 ]; then
  mapfile -t files < <(git ls-files 'algo/*.cpp' 'hal/*.cpp' 'drivers/*.cpp' 'config/*.cpp' 'app/*.cpp' 'sim/*.cpp')
else
  files=("$@")
fi
out=$(clang-tidy -p build/default --quiet --extra-arg=-Wno-unknown-warning-option "${files[@]}" 2>/dev/null || true)
if grep -q "warning:\|error:" <<<"$out"; then
  echo "$out"
  echo "tidy: findings above" >&2
  exit 1
fi
echo "tidy: ${#files[@]} files clean"
