#!/usr/bin/env bash
# run_guest_tests.sh [options] TEST...
#
# Runs test programs inside a stock Debian kernel under qemu (software
# emulation), where CAN, CAN_RAW and vcan exist: boots the kernel with an
# initramfs of busybox, the four CAN modules and the programs, runs each TEST
# in order in the guest with vcan0 up, and reads the result lines
#     OVICUT-KERNEL-RESULT <name> rc=<N>
# back from the serial log. docs/kernel-tests.md tells the whole story.
#
# TEST      an executable: an ELF program (static, or dynamic: its shared
#           libraries and loader are copied in) or a guest shell script
#           (#!/bin/sh, busybox). Its base name names it; names are unique.
# Options:
#   --file PATH        copy PATH into the guest's /ovicut/bin (on PATH) without
#                      running it: programs a guest script starts. Repeatable.
#   --env NAME=VALUE   export NAME=VALUE to every test in the guest. Repeatable.
#   --work DIR         work folder (initramfs, serial log); default ./kernel-guest
#   --cache DIR        kernel cache; default $OVICUT_KERNEL_CACHE or WORK/cache
#   --test-timeout S   each test is killed after S seconds in the guest (60)
#   --boot-timeout S   qemu is killed after S seconds in all (240)
#   --allow-skips      accept gtest's "[  SKIPPED ]" in a test's output; by
#                      default a test that skips in the guest FAILS, since the
#                      guest is where vcan exists and nothing may skip there.
# Environment: OVICUT_KERNEL_CACHE (as --cache), OVICUT_KERNEL_QEMU (the qemu
# binary), and those of fetch_kernel.sh (OVICUT_KERNEL_DEB, ..._NO_UPDATE).
# Exit: 0 every test ran and returned 0; 1 a test failed, was skipped, timed
# out or never ran, or the guest did not come up; 2 usage; 77 qemu, busybox,
# cpio or the kernel package is not available here (ctest: skipped); with
# the CI environment variable set that is 1 (failed) instead.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
readonly SKIP=77
readonly MODULES=(can-dev can can-raw vcan)  # no modules.dep: insmod in this order

say() { printf 'kernel-tests: %s\n' "$*"; }
die() { say "ERROR: $*"; exit 1; }
# In CI (the CI environment variable set, not "0" or "false") nothing may
# skip: qemu, busybox and the kernel are all to be had there (setup.sh,
# fetch_kernel.sh), so a missing one is a broken CI, not an absent feature.
in_ci() { [[ -n ${CI:-} && ${CI:-} != 0 && ${CI:-} != false ]]; }
skip() {
  if in_ci; then
    say "FAIL: would skip, but CI is set (CI=$CI) and kernel tests may not skip there: $*"
    exit 1
  fi
  say "SKIPPED: $*"
  exit "$SKIP"
}
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 2; }

work=$PWD/kernel-guest
cache=${OVICUT_KERNEL_CACHE:-}
test_timeout=60
boot_timeout=240
allow_skips=0
tests=()
files=()
envs=()
while (($#)); do
  case $1 in
    --file) files+=("${2:?--file PATH}"); shift 2 ;;
    --env) [[ ${2:-} == [A-Za-z_]*=* ]] || usage; envs+=("$2"); shift 2 ;;
    --work) work=${2:?}; shift 2 ;;
    --cache) cache=${2:?}; shift 2 ;;
    --test-timeout) test_timeout=${2:?}; shift 2 ;;
    --boot-timeout) boot_timeout=${2:?}; shift 2 ;;
    --allow-skips) allow_skips=1; shift ;;
    -h | --help) usage ;;
    --) shift; tests+=("$@"); break ;;
    -*) usage ;;
    *) tests+=("$1"); shift ;;
  esac
done
((${#tests[@]})) || usage
[[ $test_timeout =~ ^[0-9]+$ && $boot_timeout =~ ^[0-9]+$ ]] || usage
for f in "${tests[@]}" "${files[@]}"; do
  [[ -f $f && -x $f ]] || die "$f is not an executable file (is it built?)"
done
names=()
for t in "${tests[@]}"; do
  n=$(basename "$t")
  [[ " ${names[*]} " != *" $n "* ]] || die "two tests named $n"
  names+=("$n")
done

# --- what the host must have ----------------------------------------------
qemu=$(command -v "${OVICUT_KERNEL_QEMU:-qemu-system-x86_64}" || true)
[[ -n $qemu ]] || skip "qemu-system-x86_64 is not installed (Debian package qemu-system-x86)"
busybox=$(command -v busybox || true)
[[ -n $busybox ]] || skip "busybox is not installed (Debian package busybox-static)"
for tool in cpio gzip timeout; do
  command -v "$tool" >/dev/null || skip "$tool is not installed"
done

mkdir -p "$work"
work=$(cd "$work" && pwd)
cache=${cache:-$work/cache}

# --- (1) the kernel --------------------------------------------------------
set +e
kroot=$("$here/fetch_kernel.sh" "$cache")
rc=$?
set -e
((rc == 0)) || { ((rc == SKIP)) && skip "no Debian kernel package to boot (see above)"; die "fetching the kernel failed"; }
vmlinuz=$(compgen -G "$kroot/boot/vmlinuz-*" | head -n1)
kver=${vmlinuz##*/vmlinuz-}
moddir=$kroot/lib/modules/$kver/kernel
say "kernel $kver from $kroot"

# --- (2) the initramfs -----------------------------------------------------
root=$work/initramfs
rm -rf "$root"
mkdir -p "$root"/{bin,dev,proc,sys,tmp,run,etc,lib/modules/ovicut,ovicut/bin}

is_elf() { [[ $(head -c4 "$1" | od -An -tx1 | tr -d ' ') == 7f454c46 ]]; }

# Copies a file to the same path inside the initramfs (following links).
copy_to_root() {
  local dest=$root$1
  [[ -e $dest ]] && return 0
  mkdir -p "$(dirname "$dest")"
  cp -L "$1" "$dest"
}

# A dynamic ELF brings its loader and every library ldd resolves; a static
# one needs nothing. Fails loudly on a library ldd cannot find.
copy_libraries() {
  local elf=$1 line lib
  is_elf "$elf" || return 0
  local ldd_out
  ldd_out=$(ldd "$elf" 2>&1 || true)
  [[ $ldd_out == *"not a dynamic executable"* || $ldd_out == *"statically linked"* ]] && return 0
  if grep -q 'not found' <<<"$ldd_out"; then
    die "$elf: shared libraries not found: $(grep 'not found' <<<"$ldd_out" | tr -s ' \t' ' ')"
  fi
  while read -r line; do
    lib=""
    if [[ $line == *"=> /"* ]]; then
      lib=${line#*=> }
      lib=${lib%% (*}
    elif [[ $line == /* ]]; then
      lib=${line%% (*}  # the loader: /lib64/ld-linux-x86-64.so.2
    fi
    [[ -n $lib ]] && copy_to_root "$lib"
  done <<<"$ldd_out"
}

cp -L "$busybox" "$root/bin/busybox"
copy_libraries "$busybox"

for m in "${MODULES[@]}"; do
  src=$(find "$moddir" \( -name "$m.ko" -o -name "$m.ko.xz" -o -name "$m.ko.zst" -o -name "$m.ko.gz" \) | head -n1)
  [[ -n $src ]] || die "module $m not found below $moddir"
  case $src in
    *.xz) xz -dc "$src" >"$root/lib/modules/ovicut/$m.ko" ;;
    *.zst) zstd -qdc "$src" >"$root/lib/modules/ovicut/$m.ko" ;;
    *.gz) gzip -dc "$src" >"$root/lib/modules/ovicut/$m.ko" ;;
    *) cp "$src" "$root/lib/modules/ovicut/$m.ko" ;;
  esac
done

: >"$root/ovicut/tests.list"
for f in "${tests[@]}" "${files[@]}"; do
  dest=$root/ovicut/bin/$(basename "$f")
  [[ -e $dest ]] || { cp -L "$f" "$dest"; chmod 755 "$dest"; copy_libraries "$f"; }
done
printf '%s\n' "${names[@]}" >"$root/ovicut/tests.list"
{
  echo "export OVICUT_KERNEL_GUEST=1 OVICUT_CAN_INTERFACE=vcan0 GTEST_COLOR=no HOME=/tmp TMPDIR=/tmp"
  for e in "${envs[@]}"; do printf 'export %q\n' "$e"; done
} >"$root/ovicut/env"

# The console node lets the kernel hand /init its stdout; without root no
# mknod, and /init reopens /dev/console from devtmpfs anyway.
mknod -m 600 "$root/dev/console" c 5 1 2>/dev/null || true
mknod -m 666 "$root/dev/null" c 1 3 2>/dev/null || true

cat >"$root/init" <<EOF
#!/bin/busybox sh
# Generated by scripts/kernel/run_guest_tests.sh: set up CAN, run the tests.
/bin/busybox mount -t proc proc /proc
/bin/busybox mount -t sysfs sysfs /sys
/bin/busybox mount -t devtmpfs devtmpfs /dev
/bin/busybox --install -s /bin
export PATH=/ovicut/bin:/bin
mount -t tmpfs tmpfs /tmp
mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm
exec </dev/console >/dev/console 2>&1
echo "OVICUT-KERNEL-BOOTED \$(uname -r)"
ok=1
for m in ${MODULES[*]}; do
  insmod /lib/modules/ovicut/\$m.ko || { echo "OVICUT-KERNEL-SETUP-ERROR insmod \$m"; ok=0; }
done
ip link set lo up
ip link add dev vcan0 type vcan && ip link set up vcan0 || { echo "OVICUT-KERNEL-SETUP-ERROR vcan0"; ok=0; }
if [ \$ok = 1 ]; then
  echo "OVICUT-KERNEL-SETUP ok"
  . /ovicut/env
  for t in \$(cat /ovicut/tests.list); do
    echo "OVICUT-KERNEL-START \$t"
    (cd /tmp && exec timeout -s KILL $test_timeout /ovicut/bin/\$t)
    rc=\$?
    echo "OVICUT-KERNEL-RESULT \$t rc=\$rc"
  done
else
  echo "OVICUT-KERNEL-SETUP failed"
  ip link 2>&1; dmesg | tail -n 30
fi
echo "OVICUT-KERNEL-DONE"
sync
poweroff -f
EOF
chmod 755 "$root/init"

initrd=$work/initrd.gz
(cd "$root" && find . -print0 | cpio --null -o -H newc -R 0:0 --quiet | gzip -1 >"$initrd")
say "initramfs $(du -h "$initrd" | cut -f1) with ${#names[@]} test(s): ${names[*]}"

# --- (3) boot --------------------------------------------------------------
# tcg: /dev/kvm exists on these machines but is not usable. panic=-1 and
# -no-reboot turn a dead init into a qemu exit instead of a hang.
log=$work/serial.log
start=$SECONDS
set +e
timeout -k 5 "$boot_timeout" "$qemu" -accel tcg -cpu max -m 512 -smp 1 -nographic -no-reboot -nic none \
  -kernel "$vmlinuz" -initrd "$initrd" -append 'console=ttyS0 quiet panic=-1' </dev/null >"$log.raw" 2>&1
qrc=$?
set -e
tr -d '\r' <"$log.raw" >"$log"
say "guest ran $((SECONDS - start)) s (qemu exit $qrc); serial log: $log"

# --- results ---------------------------------------------------------------
section() {  # the guest output of test $1
  awk -v n="$1" '$0 == "OVICUT-KERNEL-START " n {on=1} on {print} on && index($0, "OVICUT-KERNEL-RESULT " n " ") == 1 {exit}' "$log"
}

failed=0
if ((qrc == 124 || qrc == 137)); then
  say "FAIL: qemu did not finish within $boot_timeout s"
  failed=1
fi
if ! grep -qx 'OVICUT-KERNEL-SETUP ok' "$log"; then
  say "FAIL: the guest did not set up CAN (modules, vcan0); last lines of the serial log:"
  tail -n 60 "$log"
  exit 1
fi
for n in "${names[@]}"; do
  line=$(grep -m1 "^OVICUT-KERNEL-RESULT $n rc=" "$log" || true)
  if [[ -z $line ]]; then
    say "FAIL: $n never finished in the guest; its output:"
    section "$n" | tail -n 80
    failed=1
    continue
  fi
  echo "$line"
  rc=${line##*rc=}
  if [[ $rc != 0 ]]; then
    ((rc == 137)) && say "$n was killed after $test_timeout s"
    say "FAIL: $n returned $rc; its output:"
    section "$n" | tail -n 120
    failed=1
  elif ((!allow_skips)) && skipped=$(section "$n" | grep '^\[  SKIPPED \]'); then
    say "FAIL: $n skipped tests inside the guest, where nothing may skip:"
    printf '%s\n' "$skipped"
    failed=1
  fi
done
grep -qx 'OVICUT-KERNEL-DONE' "$log" || { say "FAIL: the guest did not reach the end of its test list"; failed=1; }
if ((failed)); then
  exit 1
fi
say "PASS: ${#names[@]} test(s) ran in the guest and returned 0"
