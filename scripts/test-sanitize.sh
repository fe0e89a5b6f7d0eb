#!/usr/bin/env bash
# Address + undefined sanitizer build; runs the unit and simulation tests
# (not the kernel, script or benchmark ones).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
. scripts/ccache-env.sh
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j"$(nproc)"
# Two GigE Vision loopback cases run in the Release suite only: under the
# sanitizers the in-process Aravis fake camera and the stream miss their frame
# timing ("frame refused by the stream", then a frame timeout), which is the
# instrumented test rig, not a memory or UB finding (docs/decisions.md; open).
ctest --preset sanitize -j"$(nproc)" \
  -E '^GenicamLoopback\.(FullScanSequenceBothFormats|CameraStoppingMidScanAndComingBack)$'
