#!/bin/sh
# Runs a node image under QEMU for SECONDS of virtual time and checks that its
# CAN frames leave UART0 as SLCAN lines: at least COUNT lines of each frame id
# given (3 hex digits). Prints how many of each it saw.
#   expect_slcan.sh RUNNER IMAGE SECONDS COUNT ID...
set -u
runner=$1 image=$2 seconds=$3 count=$4
shift 4
out=$(UGV_QEMU_TIMEOUT=$seconds "$runner" "$image" 2>/dev/null | tr '\r' '\n')
status=0
for id in "$@"; do
  n=$(printf '%s\n' "$out" | grep -c "^t$id")
  echo "frame $id: $n lines"
  [ "$n" -ge "$count" ] || status=1
done
exit $status
