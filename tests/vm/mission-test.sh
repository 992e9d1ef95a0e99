#!/bin/bash
# The thesis obstacle mission on the real Linux CAN stack: the plant and the
# three nodes as separate processes on the VM's vcan0 (tests/vm/mission.sh),
# then, on the host, the master's log of that run replayed offline must make
# the master send what it sent live.
#   mission-test.sh UGV_STATIC UGV SCENARIO_FILE TIME_SCALE
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: mission-test.sh UGV_STATIC UGV SCENARIO_FILE TIME_SCALE" >&2; exit 2; }
ugv_static=$1 ugv=$2 scenario=$3 k=$4
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d /tmp/ugv-vm-mission.XXXXXX)
[ "${UGV_VM_KEEP:-0}" = 1 ] || trap 'rm -rf "$out"' EXIT
status=0
"$here/run-vm.sh" --mem 768 --add "$ugv_static=ugv" --add "$scenario" --out "$out" \
  "$here/mission.sh" "$k" "/bin/$(basename "$scenario")" || status=$?
[ "$status" -eq 0 ] || { echo "mission-test: the VM run failed (status $status)"; exit 1; }
[ -f "$out/master.log" ] || { echo "mission-test: the master's log did not come back from the VM"; exit 1; }
# glibc picks FMA and AVX2 variants of some libm functions where the CPU has
# them, and their last bit may differ from the plain ones the VM's emulated CPU
# gets: the host's are switched off, so that both run the same arithmetic.
echo "mission-test: replaying the master's log of the VM run on the host"
GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA "$ugv" replay "$out/master.log" --scenario "$scenario" --every 10
