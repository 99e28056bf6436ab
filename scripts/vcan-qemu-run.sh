#!/bin/bash
# Runs a test binary inside Debian's stock kernel booted under qemu (TCG, no KVM needed) with a
# real vcan0, and exits with the test's exit code. Used by the CTest vcan.socketcan_under_qemu.
#
#   scripts/vcan-qemu-run.sh TEST_BINARY [INIT_BINARY] [CACHE_DIR] [-- TEST_ARGS...]
#
# The kernel (vmlinuz + the four CAN modules) is fetched once with `apt-get download` of the
# linux-image package the linux-image-amd64 metapackage points at, and cached in
# CACHE_DIR/<kernel version> (default build/vcan-qemu-cache). Exit codes: the test's own,
# 77 = skipped (qemu not installable here), 124 = qemu timed out, 125 = the guest reported nothing.
set -euo pipefail

test_bin=${1:?usage: vcan-qemu-run.sh TEST_BINARY [INIT_BINARY] [CACHE_DIR] [-- ARGS]}
init_bin=${2:-}
cache_root=${3:-build/vcan-qemu-cache}
shift $(( $# < 3 ? $# : 3 ))
[ "${1:-}" = "--" ] && shift
test_args="$*"
here=$(cd "$(dirname "$0")/.." && pwd)

log() { echo "vcan-qemu: $*" >&2; }

if ! command -v qemu-system-x86_64 >/dev/null 2>&1; then
  if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    log "installing qemu-system-x86 and cpio"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends qemu-system-x86 cpio >&2 || true
  fi
  if ! command -v qemu-system-x86_64 >/dev/null 2>&1; then
    echo "SKIP: qemu-system-x86_64 is not installed and cannot be installed here (apt-get install qemu-system-x86 cpio)"
    exit 77
  fi
fi
for tool in cpio gzip dpkg-deb apt-cache apt-get timeout; do
  command -v "$tool" >/dev/null 2>&1 || { log "missing tool: $tool"; exit 125; }
done

resolve_kpkg() {
  apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}'
}
kpkg=$(resolve_kpkg)
if [ -z "$kpkg" ] && [ "$(id -u)" -eq 0 ]; then
  log "apt lists empty: apt-get update"
  apt-get update -qq >&2 || true
  kpkg=$(resolve_kpkg)
fi
[ -n "$kpkg" ] || { log "cannot resolve the kernel package behind linux-image-amd64"; exit 125; }
kver=${kpkg#linux-image-}
cache="$cache_root/$kver"
vmlinuz="$cache/boot/vmlinuz-$kver"
moddir="$cache/lib/modules/$kver/kernel"
if [ ! -f "$vmlinuz" ] || [ ! -d "$moddir/net/can" ]; then
  mkdir -p "$cache"
  log "fetching $kpkg (once; cached in $cache)"
  (cd "$cache" && apt-get download "$kpkg" >&2 2>/dev/null) || (cd "$cache" && apt-get download "$kpkg" >&2)
  deb=$(ls "$cache"/"${kpkg}"_*.deb | head -1)
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$cache" "./boot/vmlinuz-$kver" \
    "./lib/modules/$kver/kernel/net/can" "./lib/modules/$kver/kernel/drivers/net/can"
  rm -f "$deb"
fi

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage"/{proc,sys,dev,tmp,lib/can}
if [ -z "$init_bin" ]; then
  init_bin="$stage/vcan_init.bin"
  gcc -O2 -static -s -o "$init_bin" "$here/tests/vcan/vcan_init.c"
fi
install -m 755 "$init_bin" "$stage/init"
install -m 755 "$test_bin" "$stage/test"
printf '%s\n' "$test_args" > "$stage/test.args"
# A dynamic test binary needs its libraries at the same paths in the guest.
if ldd "$test_bin" >/dev/null 2>&1; then
  for lib in $(ldd "$test_bin" | awk '{for (i=1;i<=NF;i++) if ($i ~ /^\//) print $i}'); do
    install -D -m 755 "$(readlink -f "$lib")" "$stage$lib"
  done
fi
: > "$stage/modules.load"
for m in drivers/net/can/dev/can-dev drivers/net/can/vcan net/can/can net/can/can-raw; do
  name=$(basename "$m").ko
  src="$moddir/$m.ko"
  [ -f "$src" ] || src="$moddir/$m.ko.xz"
  [ -f "$src" ] || { log "module $m missing in $kpkg"; exit 125; }
  cp "$src" "$stage/lib/can/$name"
  echo "/lib/can/$name" >> "$stage/modules.load"
done
initrd="$stage.initrd.gz"
(cd "$stage" && find . | cpio -o -H newc --quiet | gzip -1) > "$initrd"
trap 'rm -rf "$stage" "$initrd"' EXIT

serial="$stage.serial.log"
set +e
timeout 300 qemu-system-x86_64 -kernel "$vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 quiet panic=-1" -nographic -m 512 -no-reboot -nic none \
  -device isa-debug-exit,iobase=0xf4,iosize=0x04 </dev/null >"$serial" 2>&1
q=$?
set -e
tr -d '\r' < "$serial" | sed 's/\x1b[[0-9;?]*[a-zA-Z]//g' | grep -v -e '^SeaBIOS' -e '^iPXE' -e '^Booting' || true
rm -f "$serial"
if [ "$q" -eq 124 ]; then log "qemu timed out"; exit 124; fi
if [ $((q & 1)) -eq 1 ]; then exit $((q >> 1)); fi
log "the guest reported no exit status (qemu exit $q): kernel panic or missing /init"
exit 125
