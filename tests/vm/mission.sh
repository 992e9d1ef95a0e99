#!/bin/sh
# Inside the VM: the thesis obstacle mission with every node its own process on
# vcan0, as on a bench: the plant (the simulated vehicle, its sensors on
# pseudo-terminals), then the master, compass and gps_lrf nodes, all at time
# scale K. Then each node is stopped with SIGINT (it prints its slot table),
# and the nodes' candump logs must agree frame for frame. Everything goes to
# /out (logs, the plant's summary) for the host to look at.
#   mission.sh K SCENARIO_FILE
k=$1
scenario=$2
say() { echo "vm: $*"; }
show() { sed 's/^/vm:   /' "$1"; }
mkdir -p /out /tmp/lines
cp "$scenario" /out/scenario.json
t0=$(date +%s)
ugv plant --can vcan0 --scenario "$scenario" --time-scale "$k" --gps /tmp/lines/gps --lrf /tmp/lines/lrf \
  --compass /tmp/lines/compass --out /out/plant --log /out/plant.log >/out/plant.txt 2>&1 &
plant=$!
for i in $(seq 100); do [ -e /tmp/lines/compass ] && break; sleep 0.1; done
[ -e /tmp/lines/compass ] || { say "the plant made no pseudo-terminals"; show /out/plant.txt; exit 1; }
ugv node master --can vcan0 --scenario "$scenario" --time-scale "$k" --log /out/master.log --quiet \
  >/out/master.txt 2>&1 &
master=$!
ugv node compass --can vcan0 --compass /tmp/lines/compass --time-scale "$k" --log /out/compass.log --quiet \
  >/out/compass.txt 2>&1 &
compass=$!
ugv node gps-lrf --can vcan0 --gps /tmp/lines/gps --lrf /tmp/lines/lrf --time-scale "$k" --log /out/gps_lrf.log \
  --quiet >/out/gps_lrf.txt 2>&1 &
gps_lrf=$!
say "plant $plant, master $master, compass $compass, gps_lrf $gps_lrf at time scale $k"
# A node that died at the start leaves the plant waiting for its heartbeat:
# stop it in time for the VM to report (the VM's own limit is 500 s).
( sleep 400; kill -INT $plant 2>/dev/null ) &
watchdog=$!
wait $plant
mission=$?
kill $watchdog 2>/dev/null
say "the plant ended with status $mission after $(( $(date +%s) - t0 )) s"
kill -INT $master $compass $gps_lrf
wait $master; s_master=$?
wait $compass; s_compass=$?
wait $gps_lrf; s_gps_lrf=$?
say "nodes stopped: master $s_master, compass $s_compass, gps_lrf $s_gps_lrf"
say "--- plant"
show /out/plant.txt
for n in master compass gps_lrf; do
  say "--- $n"
  show /out/$n.txt
done
say "--- summary.json"
show /out/plant/summary.json
say "--- the nodes' logs"
ugv bus agree /out/plant.log /out/master.log /out/compass.log /out/gps_lrf.log >/out/agree.txt 2>&1
agree=$?
show /out/agree.txt
rm -f /out/plant/can.log  # the plant's log holds the same frames
say "--- the master's log replayed (in the VM)"
ugv replay /out/master.log --every 10 >/out/replay.txt 2>&1
replay=$?
show /out/replay.txt
[ $mission -eq 0 ] || { say "FAILED: the mission did not succeed"; exit 1; }
[ $agree -eq 0 ] || { say "FAILED: the nodes' logs do not agree"; exit 1; }
[ $replay -eq 0 ] || { say "FAILED: the replay of the master's log differs from the live master"; exit 1; }
[ $s_master -eq 0 ] && [ $s_compass -eq 0 ] && [ $s_gps_lrf -eq 0 ] || { say "FAILED: a node did not stop cleanly"; exit 1; }
say "mission succeeded, the logs agree, the replay matches"
exit 0
