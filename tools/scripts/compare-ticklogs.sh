#!/usr/bin/env bash
# Compares the decoded tick logs of two output folders (reproducible-outputs.sh)
# record for record, leaving out the machines named on the command line (those
# a change added or removed; every other machine's transitions must be equal,
# at the same tick, slot and time):
#   tools/scripts/compare-ticklogs.sh UGV DIR_A DIR_B [MACHINE...]
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 UGV_BINARY DIR_A DIR_B [MACHINE...]" >&2; exit 2; }
ugv=$1 a=$2 b=$3
shift 3
# (A name as the decoder prints it may run into its neighbours: matched anywhere.)
pattern='^$'
for m in "$@"; do pattern="$pattern|$m"; done
status=0
while IFS= read -r log; do
  rel=${log#"$a"/}
  [ -f "$b/$rel" ] || { echo "only in $a: $rel"; status=1; continue; }
  # Records only (the header counts them), the columns split by whitespace so
  # that a long name running into the next column compares the same.
  if ! diff <("$ugv" log decode "$log" | grep -v '^#' | grep -Ev "$pattern" | awk '{$1=$1; print}') \
            <("$ugv" log decode "$b/$rel" | grep -v '^#' | grep -Ev "$pattern" | awk '{$1=$1; print}') >/dev/null; then
    echo "differs: $rel"
    status=1
  fi
done < <(find "$a" -name '*.ticklog' | sort)
[ $status -eq 0 ] && echo "tick logs equal (leaving out: ${*:-nothing})"
exit $status
