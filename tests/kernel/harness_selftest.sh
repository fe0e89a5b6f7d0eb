#!/usr/bin/env bash
# harness_selftest.sh RUN_GUEST_TESTS WORKDIR
#
# Checks the kernel harness's decisions without booting anything: a fake
# kernel package (dpkg-deb) and a fake qemu that unpacks the initramfs it is
# given and prints the serial log a guest would. Covers: skip (77) when qemu
# or the kernel is missing, failure on a missing program, and the verdict
# from the result lines (pass, non-zero rc, missing line, gtest skip, no CAN
# set-up, timeout).
set -euo pipefail
run=${1:?usage: harness_selftest.sh RUN_GUEST_TESTS WORKDIR}
w=${2:?}
rm -rf "$w"
mkdir -p "$w/bin" "$w/pkg/DEBIAN" "$w/pkg/boot"
fails=0
expect() {  # expect RC DESCRIPTION -- command...
  local want=$1 what=$2 got=0
  shift 3
  "$@" >"$w/out.txt" 2>&1 || got=$?
  if [[ $got == "$want" ]]; then
    echo "ok   $what (exit $got)"
  else
    echo "FAIL $what: exit $got, expected $want; output:"
    sed 's/^/    /' "$w/out.txt"
    fails=$((fails + 1))
  fi
}
expect_output() {  # the last command's output holds this text
  grep -qF -- "$1" "$w/out.txt" || { echo "FAIL output lacks '$1'"; fails=$((fails + 1)); }
}

# A fake kernel package: a vmlinuz and the four modules, one of them as .ko.xz.
m=$w/pkg/lib/modules/0.0-fake/kernel
mkdir -p "$m/net/can" "$m/drivers/net/can/dev"
echo kernel >"$w/pkg/boot/vmlinuz-0.0-fake"
echo can-dev >"$m/drivers/net/can/dev/can-dev.ko"
echo can >"$m/net/can/can.ko"
echo can-raw >"$m/net/can/can-raw.ko"
echo vcan | xz >"$m/drivers/net/can/vcan.ko.xz"
printf 'Package: linux-image-0.0-fake\nVersion: 1\nArchitecture: amd64\nMaintainer: ovicut\nDescription: fake\n' \
  >"$w/pkg/DEBIAN/control"
dpkg-deb -b "$w/pkg" "$w/linux-image-0.0-fake.deb" >/dev/null
export OVICUT_KERNEL_DEB=$w/linux-image-0.0-fake.deb OVICUT_KERNEL_NO_UPDATE=1

# The fake qemu: checks the initramfs, then plays the guest per FAKE_GUEST.
cat >"$w/bin/fake-qemu" <<'EOF'
#!/usr/bin/env bash
set -euo pipefail
while (($#)); do [[ $1 == -initrd ]] && initrd=$2; shift; done
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
(cd "$d" && gzip -dc "$initrd" | cpio -id --quiet)
for f in init bin/busybox lib/modules/ovicut/{can-dev,can,can-raw,vcan}.ko ovicut/tests.list; do
  [[ -e $d/$f ]] || { echo "fake-qemu: initramfs lacks $f"; exit 3; }
done
grep -qx vcan "$d/lib/modules/ovicut/vcan.ko" || { echo "fake-qemu: vcan.ko not decompressed"; exit 3; }
echo "OVICUT-KERNEL-BOOTED 0.0-fake"
[[ $FAKE_GUEST == nosetup ]] && { echo "OVICUT-KERNEL-SETUP failed"; echo OVICUT-KERNEL-DONE; exit 0; }
echo "OVICUT-KERNEL-SETUP ok"
[[ $FAKE_GUEST == hang ]] && sleep 30
first=1
while read -r t; do
  printf 'OVICUT-KERNEL-START %s\r\n' "$t"
  rc=0
  if ((first)); then
    case $FAKE_GUEST in
      fail) rc=1 ;;
      skip) echo "[  SKIPPED ] 1 test, listed below:" ;;
      lost) first=0; continue ;;
    esac
  fi
  first=0
  printf 'OVICUT-KERNEL-RESULT %s rc=%d\r\n' "$t" "$rc"
done <"$d/ovicut/tests.list"
echo OVICUT-KERNEL-DONE
EOF
printf '#!/bin/sh\nexit 0\n' >"$w/prog_a"
printf '#!/bin/sh\nexit 0\n' >"$w/prog_b"
chmod +x "$w/bin/fake-qemu" "$w/prog_a" "$w/prog_b"
q=$w/bin/fake-qemu
a=(--work "$w/guest" --boot-timeout 5 "$w/prog_a" "$w/prog_b")

expect 77 "no qemu: skipped" -- env -u CI OVICUT_KERNEL_QEMU=/nonexistent/qemu bash "$run" "${a[@]}"
expect_output "qemu-system-x86_64 is not installed"
# In CI a skip is a failure; CI=false is not CI.
expect 1 "no qemu with CI set: failed" -- env CI=true OVICUT_KERNEL_QEMU=/nonexistent/qemu bash "$run" "${a[@]}"
expect_output "but CI is set"
expect 77 "no qemu with CI=false: skipped" -- env CI=false OVICUT_KERNEL_QEMU=/nonexistent/qemu bash "$run" "${a[@]}"
# No kernel package: apt that knows nothing, an empty cache.
printf '#!/bin/sh\nexit 0\n' >"$w/bin/apt-cache"
printf '#!/bin/sh\nexit 100\n' >"$w/bin/apt-get"
chmod +x "$w/bin/apt-cache" "$w/bin/apt-get"
expect 77 "no kernel package: skipped" -- env -u OVICUT_KERNEL_DEB -u CI PATH="$w/bin:$PATH" \
  OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" --cache "$w/empty-cache" "${a[@]}"
expect_output "no Debian kernel package"
expect 1 "no kernel package with CI set: failed" -- env -u OVICUT_KERNEL_DEB CI=1 PATH="$w/bin:$PATH" \
  OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" --cache "$w/empty-cache" "${a[@]}"
expect_output "but CI is set"
# apt names a kernel but the download fails (no mirror): skipped too.
printf '#!/bin/sh\necho "linux-image-amd64"\necho "  Depends: linux-image-9.9-fake"\n' >"$w/bin/apt-cache"
expect 77 "kernel download fails: skipped" -- env -u OVICUT_KERNEL_DEB -u CI PATH="$w/bin:$PATH" \
  OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" --cache "$w/empty-cache" "${a[@]}"
expect_output "apt-get download linux-image-9.9-fake failed"
# Offline with a kernel cached earlier: that one is used.
printf '#!/bin/sh\nexit 0\n' >"$w/bin/apt-cache"
expect 0 "kernel from a given .deb: passed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" "${a[@]}"
expect 0 "offline, kernel cached: passed" -- env -u OVICUT_KERNEL_DEB PATH="$w/bin:$PATH" OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" "${a[@]}"
expect_output "using cached linux-image-0.0-fake"
expect 1 "missing program: failed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" --work "$w/guest" "$w/nonexistent"
expect 2 "no program: usage" -- env OVICUT_KERNEL_QEMU="$q" bash "$run" --work "$w/guest"
expect 1 "two programs of one name: failed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" --work "$w/guest" "$w/prog_a" "$w/prog_a"

expect 0 "every program rc=0: passed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=pass bash "$run" "${a[@]}"
expect_output "OVICUT-KERNEL-RESULT prog_b rc=0"
expect 1 "a program rc=1: failed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=fail bash "$run" "${a[@]}"
expect_output "FAIL: prog_a returned 1"
expect 1 "a gtest skip in the guest: failed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=skip bash "$run" "${a[@]}"
expect 0 "a gtest skip with --allow-skips: passed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=skip bash "$run" --allow-skips "${a[@]}"
expect 1 "a result line missing: failed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=lost bash "$run" "${a[@]}"
expect_output "prog_a never finished"
expect 1 "CAN set-up failed in the guest: failed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=nosetup bash "$run" "${a[@]}"
expect 1 "guest hangs: killed, failed" -- env OVICUT_KERNEL_QEMU="$q" FAKE_GUEST=hang bash "$run" "${a[@]}"
expect_output "did not finish within 5 s"

if ((fails)); then
  echo "harness_selftest: $fails check(s) failed"
  exit 1
fi
echo "harness_selftest: all checks passed"
