#!/usr/bin/env bash
# Installs what ovicut needs from Debian 12 packages, idempotently.
# Usage: setup.sh [build|test|bench]   (test adds the test tools: mbpoll, qemu, ...;
#        bench the benchmark-only ones: PCL, hyperfine, time)
set -euo pipefail
what=${1:-build}

build_pkgs=(build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev libmodbus-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcivetweb-dev libmosquitto-dev libaravis-dev
  libusb-1.0-0-dev zlib1g-dev)
# libusb-1.0-0-dev and zlib1g-dev: aravis-0.8.pc lists them in Requires.private,
# which pkg-config checks, but libaravis-dev does not depend on them.
# mbpoll: a standard Modbus client against the valve-terminal simulator;
# qemu/busybox/cpio: the kernel CAN tests in a Debian kernel under qemu;
# clang-format: the format check (tests/format); clang-14 + libfuzzer-14-dev:
# the libFuzzer targets (tests/fuzz, scripts/test-fuzz.sh);
# chromium/chromium-driver/python3-selenium: the HMI's browser test (tests/hmi);
# mosquitto/mosquitto-clients: the real broker and mosquitto_sub of tests/mqtt; openssl: its TLS test's certificates.
# aravis-tools-cli/aravis-tools: arv-tool reading the GenICam camera simulator (tests/genicam_camera).
test_pkgs=(mbpoll qemu-system-x86 busybox-static cpio kmod xz-utils zstd clang-format clang-14 libfuzzer-14-dev
  chromium chromium-driver python3-selenium mosquitto mosquitto-clients aravis-tools-cli aravis-tools openssl)
# The plan benchmark (scripts/bench-plan.sh): PCL side by side, process
# start with hyperfine, peak RSS with /usr/bin/time. Never needed to build.
bench_pkgs=(libpcl-dev hyperfine time)

pkgs=("${build_pkgs[@]}")
case "$what" in
  build) ;;
  test) pkgs+=("${test_pkgs[@]}") ;;
  bench) pkgs+=("${bench_pkgs[@]}") ;;
  *) echo "setup: unknown argument '$what' (expected build, test or bench)" >&2; exit 2 ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "setup: need root to install: ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "setup: all packages present"
