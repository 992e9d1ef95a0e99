#!/usr/bin/env bash
# Writes every --reproducible output of `ugv sim` for a fixed set of runs into
# DIR, so that two builds can be compared file for file:
#   tools/scripts/reproducible-outputs.sh BUILD/tools/ugv DIR
#   diff -r DIR_BEFORE DIR_AFTER        (summary.json's wall-clock fields are removed)
# The runs: the four thesis experiments, thesis-obstacle-2 with seed 5, two
# random fields, and thesis-obstacle-1 with drive frames.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 UGV_BINARY OUT_DIR" >&2; exit 2; }
ugv=$1
out=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
export UGV_SCENARIOS=$here/scenarios
mkdir -p "$out"
run() {  # name, args...
  local name=$1; shift
  rm -rf "${out:?}/$name"
  "$ugv" sim "$@" --reproducible --quiet --out "$out/$name" >"$out/$name.stdout" 2>"$out/$name.stderr" || true
  # Wall-clock figures differ from run to run by nature.
  if [ -f "$out/$name/summary.json" ]; then
    python3 - "$out/$name/summary.json" <<'PY'
import json, sys
p = sys.argv[1]
d = json.load(open(p))
for k in ("sim_speed", "wall_s"):
    d.pop(k, None)
json.dump(d, open(p, "w"), indent=1, sort_keys=True)
PY
  fi
  sed -i -E -e 's/[0-9.]+x real time|speed [0-9.]+x|[0-9.]+ s wall/<wall>/g' -e "s|$out/|OUT/|g" "$out/$name.stdout"
}
run thesis-waypoints thesis-waypoints
run thesis-obstacle-1 thesis-obstacle-1
run thesis-obstacle-2 thesis-obstacle-2
run thesis-prefed-1 thesis-prefed-1
run thesis-obstacle-2-seed5 thesis-obstacle-2 --seed 5
run random-17 random:17
run random-42 random:42
run drive-frames thesis-obstacle-1 --drive-frames
echo "outputs in $out"
