#!/bin/bash
# Boots Debian's kernel under QEMU with an initramfs holding busybox and PROGRAM,
# loads the CAN modules, brings up vcan0, runs PROGRAM ARGS... inside, and exits
# with its status. The kernel, modules and busybox come from the Debian packages
# linux-image-amd64 and busybox-static (./ugv installs them); a missing one is
# named. UGV_VM_KEEP=1 keeps the work directory.
#
#   run-vm.sh [--add SRC[=NAME]]... [--out DIR] [--mem MB] PROGRAM [ARGS...]
#
#   --add SRC[=NAME]  also puts the file SRC into the VM as /bin/NAME (default: its
#                     own name), e.g. the static ugv program
#   --out DIR         brings back what the program wrote into /out: the VM packs it
#                     as a tar onto a virtio disk, unpacked into DIR on the way out
#   --mem MB          the VM's memory (default 512)
set -euo pipefail
die() { echo "run-vm: $*" >&2; exit 2; }
adds=()
out=""
mem=512
while [ $# -gt 0 ]; do
  case "$1" in
    --add) [ $# -ge 2 ] || die "--add needs a file"; adds+=("$2"); shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a directory"; out=$2; shift 2 ;;
    --mem) [ $# -ge 2 ] || die "--mem needs a size in MB"; mem=$2; shift 2 ;;
    --) shift; break ;;
    -*) die "unknown option $1" ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || die "usage: run-vm.sh [--add SRC[=NAME]]... [--out DIR] [--mem MB] PROGRAM [ARGS...]"
program=$1; shift
[ -x "$program" ] || die "no program $program"
command -v qemu-system-x86_64 >/dev/null || die "qemu-system-x86_64 missing (Debian package qemu-system-x86)"
[ -x /bin/busybox ] && file_busybox=/bin/busybox || die "busybox missing (Debian package busybox-static)"
command -v cpio >/dev/null || die "cpio missing (Debian package cpio)"
kernel=$(ls -1 /boot/vmlinuz-*-amd64 2>/dev/null | sort -V | tail -1 || true)
[ -n "$kernel" ] || die "no kernel in /boot (Debian package linux-image-amd64)"
version=${kernel#/boot/vmlinuz-}
moddir=/lib/modules/$version
[ -d "$moddir" ] || die "no modules for $version in $moddir"

work=$(mktemp -d /tmp/ugv-vm.XXXXXX)
[ "${UGV_VM_KEEP:-0}" = 1 ] || trap 'rm -rf "$work"' EXIT
root=$work/root
mkdir -p "$root"/{bin,sbin,proc,sys,dev,tmp,modules,out}
cp "$file_busybox" "$root/bin/busybox"
for applet in sh mount insmod ip poweroff cat echo sleep kill mkdir ls cp tar sync date grep sed seq head tail wc cut; do
  ln -s busybox "$root/bin/$applet"
done
# Modules in dependency order; Debian may ship them xz-compressed.
modules=(net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko)
if [ -n "$out" ]; then
  modules+=(drivers/virtio/virtio_ring.ko drivers/virtio/virtio.ko drivers/virtio/virtio_pci_legacy_dev.ko
            drivers/virtio/virtio_pci_modern_dev.ko drivers/virtio/virtio_pci.ko drivers/block/virtio_blk.ko)
fi
names=()
for m in "${modules[@]}"; do
  src=$(ls "$moddir/kernel/$m"* 2>/dev/null | head -1 || true)
  [ -n "$src" ] || die "module $m not in $moddir"
  dst=$root/modules/$(basename "$m")
  names+=("$(basename "$m" .ko)")
  case "$src" in
    *.xz) command -v xz >/dev/null || die "xz missing (Debian package xz-utils) to unpack $src"; xz -dc "$src" >"$dst" ;;
    *.zst) command -v zstd >/dev/null || die "zstd missing (Debian package zstd) to unpack $src"; zstd -qdc "$src" >"$dst" ;;
    *) cp "$src" "$dst" ;;
  esac
done
cp "$program" "$root/bin/program"
for a in "${adds[@]}"; do
  src=${a%%=*}
  name=$(basename "$src")
  [ "$a" != "$src" ] && name=${a#*=}
  [ -f "$src" ] || die "no file $src to add"
  # Debug information is of no use inside and slows the boot.
  strip --strip-debug -o "$root/bin/$name" "$src" 2>/dev/null || cp "$src" "$root/bin/$name"
done
args=""
for a in "$@"; do args+=" '$a'"; done
export_out=""
if [ -n "$out" ]; then
  # The disk is a raw tar: tar reads it back whatever its size.
  truncate -s 256M "$work/out.img"
  export_out='sync; if [ -b /dev/vda ]; then (cd /out && tar -cf /dev/vda .) && echo "run-vm: /out exported"; else echo "run-vm: no export disk"; fi'
fi
cat >"$root/init" <<INIT
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mkdir -p /dev/pts
mount -t devpts devpts /dev/pts
mount -t tmpfs tmp /tmp
for m in ${names[*]}; do insmod /modules/\$m.ko || echo "run-vm: insmod \$m failed"; done
ip link add dev vcan0 type vcan && ip link set vcan0 up || echo "run-vm: no vcan0"
export PATH=/bin
cd /tmp
UGV_REQUIRE_VCAN=1 /bin/program$args
status=\$?
$export_out
echo "UGV-VM-EXIT \$status"
poweroff -f
INIT
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$work/initrd.gz"

echo "run-vm: booting $version with $(basename "$program")"
log=$work/console.log
disk=()
[ -n "$out" ] && disk=(-drive "file=$work/out.img,format=raw,if=virtio")
start=$SECONDS
timeout "${UGV_VM_TIMEOUT:-500}" qemu-system-x86_64 -m "$mem" -smp "${UGV_VM_CPUS:-1}" -nographic -no-reboot \
  -kernel "$kernel" -initrd "$work/initrd.gz" "${disk[@]}" -append "console=ttyS0 panic=-1 quiet" \
  </dev/null >"$log" 2>&1 || true
echo "run-vm: the VM ran $((SECONDS - start)) s"
sed -n '/run-vm\|\[==========\]\|\[ *OK *\]\|\[  FAILED\|\[  SKIPPED\|\[ RUN\|Failure\|Expected\|Which is\|needs\|UGV-VM-EXIT\|^vm:/p' "$log"
status=$(sed -n 's/.*UGV-VM-EXIT \([0-9]*\).*/\1/p' "$log" | tail -1)
if [ -z "$status" ]; then
  tail -40 "$log"
  die "the VM did not finish (console above)"
fi
if [ -n "$out" ]; then
  mkdir -p "$out"
  tar -xf "$work/out.img" -C "$out" 2>/dev/null || echo "run-vm: nothing came back from /out"
fi
exit "$status"
