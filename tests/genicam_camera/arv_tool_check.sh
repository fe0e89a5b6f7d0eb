#!/usr/bin/env bash
# Aravis's own tools read the camera simulator (`ovicut sim-camera`) on
# 127.0.0.1: `arv-tool-0.8 -a ADDRESS features` lists the SFNC 3D features,
# `control` reads PixelFormat and the Scan3d values and switches the format.
# Skipped (exit 77) where arv-tool-0.8 is absent, a failure when CI is set.
# Usage: arv_tool_check.sh OVICUT_BINARY
set -uo pipefail
ovicut=$1
addr=127.0.0.1
serial=OVCTEST1
if ! command -v arv-tool-0.8 >/dev/null; then
  if [ -n "${CI:-}" ]; then
    echo "arv-tool-0.8 missing in CI (scripts/setup.sh test installs aravis-tools-cli)" >&2
    exit 1
  fi
  echo "arv-tool-0.8 not installed: skipped"
  exit 77
fi
log=$(mktemp)
"$ovicut" sim-camera --address "$addr" --serial "$serial" >"$log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; rm -f "$log"' EXIT
for _ in $(seq 50); do  # up to 5 s for the camera to answer
  grep -q "GigE Vision camera" "$log" && break
  kill -0 "$pid" 2>/dev/null || { cat "$log" >&2; echo "sim-camera exited" >&2; exit 1; }
  sleep 0.1
done
fail=0
check() {  # check WHAT PATTERN OUTPUT
  if ! grep -Eq "$2" <<<"$3"; then
    echo "FAIL: $1: no match for '$2' in:" >&2
    echo "$3" >&2
    fail=1
  fi
}
features=$(timeout 10 arv-tool-0.8 -a "$addr" features 2>&1)
for f in Scan3dCoordinateScale Scan3dCoordinateOffset Scan3dInvalidDataFlag Scan3dInvalidDataValue \
  Scan3dFocalLength Scan3dPrincipalPointU Scan3dPrincipalPointV Scan3dDistanceUnit TriggerSoftware; do
  check "features lists $f" "'$f'" "$features"
done
check "features lists Coord3D_ABC32f" "EnumEntry +: 'Coord3D_ABC32f'" "$features"
check "features lists Coord3D_C16" "EnumEntry +: 'Coord3D_C16'" "$features"
out=$(timeout 10 arv-tool-0.8 -a "$addr" control PixelFormat DeviceSerialNumber Scan3dCoordinateScale 2>&1)
check "PixelFormat reads" "^PixelFormat = Coord3D_ABC32f" "$out"
check "serial reads" "^DeviceSerialNumber = $serial" "$out"
check "ABC32f scale is 1" "^Scan3dCoordinateScale = 1 mm" "$out"
timeout 10 arv-tool-0.8 -a "$addr" control PixelFormat=Coord3D_C16 >/dev/null 2>&1
out=$(timeout 10 arv-tool-0.8 -a "$addr" control PixelFormat Scan3dCoordinateScale Scan3dFocalLength 2>&1)
check "PixelFormat switched" "^PixelFormat = Coord3D_C16" "$out"
check "C16 scale" "^Scan3dCoordinateScale = 0\.[0-9]+ mm" "$out"
check "focal length" "^Scan3dFocalLength = [1-9][0-9.]* px" "$out"
[ $fail = 0 ] && echo "arv-tool reads the camera simulator: ok"
exit $fail
