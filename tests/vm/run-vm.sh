#!/bin/bash
# Boots Debian's kernel under QEMU with an initramfs holding busybox and PROGRAM,
# loads the CAN modules, brings up vcan0, runs PROGRAM ARGS... inside, and exits
# with its status. The kernel, modules and busybox come from the Debian packages
# linux-image-amd64 and busybox-static (./ugv installs them); a missing one is
# named. UGV_VM_KEEP=1 keeps the work directory.
set -euo pipefail
die() { echo "run-vm: $*" >&2; exit 2; }
[ $# -ge 1 ] || die "usage: run-vm.sh PROGRAM [ARGS...]"
program=$1; shift
[ -x "$program" ] || die "no program $program"
command -v qemu-system-x86_64 >/dev/null || die "qemu-system-x86_64 missing (Debian package qemu-system-x86)"
[ -x /bin/busybox ] && file_busybox=/bin/busybox || die "busybox missing (Debian package busybox-static)"
kernel=$(ls -1 /boot/vmlinuz-*-amd64 2>/dev/null | sort -V | tail -1 || true)
[ -n "$kernel" ] || die "no kernel in /boot (Debian package linux-image-amd64)"
version=${kernel#/boot/vmlinuz-}
moddir=/lib/modules/$version
[ -d "$moddir" ] || die "no modules for $version in $moddir"

work=$(mktemp -d /tmp/ugv-vm.XXXXXX)
[ "${UGV_VM_KEEP:-0}" = 1 ] || trap 'rm -rf "$work"' EXIT
root=$work/root
mkdir -p "$root"/{bin,sbin,proc,sys,dev,tmp,modules}
cp "$file_busybox" "$root/bin/busybox"
for applet in sh mount insmod ip poweroff cat echo sleep; do ln -s busybox "$root/bin/$applet"; done
# Modules in dependency order; Debian may ship them xz-compressed.
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  src=$(ls "$moddir/kernel/$m"* 2>/dev/null | head -1 || true)
  [ -n "$src" ] || die "module $m not in $moddir"
  dst=$root/modules/$(basename "$m")
  case "$src" in
    *.xz) xz -dc "$src" >"$dst" ;;
    *.zst) zstd -qdc "$src" >"$dst" ;;
    *) cp "$src" "$dst" ;;
  esac
done
cp "$program" "$root/bin/program"
args=""
for a in "$@"; do args+=" '$a'"; done
cat >"$root/init" <<INIT
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in can can-raw can-dev vcan; do insmod /modules/\$m.ko || echo "run-vm: insmod \$m failed"; done
ip link add dev vcan0 type vcan && ip link set vcan0 up || echo "run-vm: no vcan0"
UGV_REQUIRE_VCAN=1 /bin/program$args
echo "UGV-VM-EXIT \$?"
poweroff -f
INIT
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$work/initrd.gz"

echo "run-vm: booting $version with $(basename "$program")"
log=$work/console.log
timeout "${UGV_VM_TIMEOUT:-500}" qemu-system-x86_64 -m 512 -smp 1 -nographic -no-reboot \
  -kernel "$kernel" -initrd "$work/initrd.gz" -append "console=ttyS0 panic=-1 quiet" </dev/null >"$log" 2>&1 || true
sed -n '/run-vm\|\[==========\]\|\[ *OK *\]\|\[  FAILED\|\[  SKIPPED\|\[ RUN\|Failure\|Expected\|Which is\|needs\|UGV-VM-EXIT/p' "$log"
status=$(sed -n 's/.*UGV-VM-EXIT \([0-9]*\).*/\1/p' "$log" | tail -1)
if [ -z "$status" ]; then
  tail -40 "$log"
  die "the VM did not finish (console above)"
fi
exit "$status"
