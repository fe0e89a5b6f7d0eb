#!/usr/bin/env bash
# fetch_kernel.sh CACHE_DIR
#
# Puts a stock Debian kernel (the package that linux-image-amd64 depends on,
# e.g. linux-image-6.1.0-NN-amd64) into CACHE_DIR, extracted with dpkg -x, and
# prints the extracted root on stdout (it holds boot/vmlinuz-* and
# lib/modules/*/kernel/). Idempotent: a kernel already extracted is reused and
# nothing is downloaded.
#
# OVICUT_KERNEL_DEB=/path/linux-image-*.deb  use this package instead of apt.
# OVICUT_KERNEL_NO_UPDATE=1                  never run apt-get update.
#
# Exit: 0 done; 77 no kernel package can be had (no apt, no lists, no
# network, no cache): the caller reports that as skipped; 1 other errors.
set -euo pipefail

cache=${1:?usage: fetch_kernel.sh CACHE_DIR}
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)

say() { printf 'fetch_kernel: %s\n' "$*" >&2; }
unavailable() { say "$*"; exit 77; }

# One fetch at a time per cache (two builds may share one through OVICUT_KERNEL_CACHE).
exec 9>"$cache/.lock"
flock -w 300 9 || { say "cache $cache is locked by another run"; exit 1; }

extracted_root() {  # $1 = package name; prints its root if complete
  local root="$cache/$1/root"
  [[ -f "$cache/$1/.complete" ]] && compgen -G "$root/boot/vmlinuz-*" >/dev/null && printf '%s\n' "$root"
}

extract() {  # $1 = package name, $2 = .deb
  local dir="$cache/$1"
  rm -rf "$dir"
  mkdir -p "$dir"
  dpkg -x "$2" "$dir/root"
  compgen -G "$dir/root/boot/vmlinuz-*" >/dev/null || { say "no boot/vmlinuz-* in $2"; exit 1; }
  touch "$dir/.complete"
  printf '%s\n' "$dir/root"
}

command -v dpkg >/dev/null || unavailable "dpkg is not installed: cannot unpack a Debian kernel"

if [[ -n "${OVICUT_KERNEL_DEB:-}" ]]; then
  [[ -f "$OVICUT_KERNEL_DEB" ]] || { say "OVICUT_KERNEL_DEB=$OVICUT_KERNEL_DEB does not exist"; exit 1; }
  name=$(basename "$OVICUT_KERNEL_DEB" .deb)
  extracted_root "$name" || extract "$name" "$OVICUT_KERNEL_DEB"
  exit 0
fi

# The kernel the metapackage currently points at.
package_name() {
  command -v apt-cache >/dev/null || return 1
  apt-cache depends linux-image-amd64 2>/dev/null |
    grep -o 'Depends: <\?linux-image-[0-9][^ >]*' | head -n1 | sed 's/^Depends: <\?//'
}

updated=0
apt_update_once() {
  [[ $updated == 0 && -z "${OVICUT_KERNEL_NO_UPDATE:-}" && $(id -u) == 0 ]] || return 1
  updated=1
  say "refreshing the apt lists (apt-get update)"
  apt-get update -qq >&2 || return 1
}

pkg=$(package_name || true)
if [[ -z "$pkg" ]] && apt_update_once; then pkg=$(package_name || true); fi
if [[ -z "$pkg" ]]; then
  # Offline: fall back on any kernel extracted earlier into this cache.
  for done_mark in $(ls -t "$cache"/*/.complete 2>/dev/null || true); do
    name=$(basename "$(dirname "$done_mark")")
    if extracted_root "$name"; then say "apt knows no linux-image-amd64; using cached $name"; exit 0; fi
  done
  unavailable "apt knows no package linux-image-amd64 and nothing is cached in $cache"
fi

if extracted_root "$pkg"; then exit 0; fi

deb=$(compgen -G "$cache/${pkg}_*.deb" | head -n1 || true)
if [[ -z "$deb" ]]; then
  say "downloading $pkg into $cache"
  if ! (cd "$cache" && apt-get download -q "$pkg" >&2); then
    if ! { apt_update_once && (cd "$cache" && apt-get download -q "$pkg" >&2); }; then
      unavailable "apt-get download $pkg failed (no network to the Debian mirror?)"
    fi
  fi
  deb=$(compgen -G "$cache/${pkg}_*.deb" | head -n1 || true)
  [[ -n "$deb" ]] || unavailable "apt-get download $pkg left no .deb in $cache"
fi
extract "$pkg" "$deb"
