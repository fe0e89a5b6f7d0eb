#!/usr/bin/env bash
# The main job: install, build (Release), run a whole simulated cell cycle.
# Extra arguments go to `ovicut sim` (e.g. --carcasses 3 --report report.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
. scripts/ccache-env.sh
cmake --preset default >/dev/null
cmake --build --preset default -j"$(nproc)" --target ovicut
exec ./build/default/app/ovicut sim "$@"
