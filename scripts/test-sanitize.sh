#!/usr/bin/env bash
# Address + undefined sanitizer build; runs the unit and simulation tests
# (not the kernel, script or benchmark ones).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
. scripts/ccache-env.sh
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j"$(nproc)"
ctest --preset sanitize -j"$(nproc)"
