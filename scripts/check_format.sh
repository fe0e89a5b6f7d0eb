#!/usr/bin/env bash
# Fails when a C++ source under the project's code folders does not follow
# .clang-format (test fixtures, under fixture_* folders, are skipped).
# Usage: check_format.sh [ROOT]   (fix with clang-format -i)
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"
cf=$(command -v clang-format || command -v clang-format-14 || true)
if [ -z "$cf" ]; then
  echo "check_format: clang-format not found (scripts/setup.sh test installs it)" >&2
  exit 1
fi
dirs=()
for d in algo app config drivers hal sim tests; do [ -d "$d" ] && dirs+=("$d"); done
mapfile -d '' files < <(find "${dirs[@]}" \
  -path '*/fixture_*' -prune -o \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print0 | sort -z)
if [ ${#files[@]} -eq 0 ]; then
  echo "check_format: no sources found under $root" >&2
  exit 1
fi
if ! "$cf" --dry-run --Werror "${files[@]}"; then
  echo "check_format: the files above differ from .clang-format; run: clang-format -i FILE" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files follow .clang-format"
