#!/usr/bin/env bash
# The whole stack on the plant simulator: haul-sim plays sim/scenarios/SCENARIO.yaml with
# sim/scenarios/exp3_team.yaml (controllers on a userspace CAN bus, NatNet over UDP), and the
# real haul-mocap-bridge, four haul-agent processes and haul-planner run the mission over DDS.
# Passes when the planner exits 0 (goal reached) within 90 s and the truth CSV ends with the
# payload within 5 cm of the goal (3, 0); for exp3_disturbance the push must show in the events
# log. Runs in a private network namespace with only loopback up when it may.
#   usage: sim_mission_test.sh BIN_DIR SOURCE_DIR SCENARIO
#   (BIN_DIR: the build tree, holding sim/haul-sim, mocap_bridge/haul-mocap-bridge,
#   robot_agent/haul-agent and planner/haul-planner)
set -euo pipefail
bin=$1
src=$2
scenario=$3

source "$(dirname "$0")/../lib/private_netns.sh"
haul_private_netns sim_mission_test "$@"

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
fail() {
  echo "sim_mission_test: FAILED: $*"
  for f in "$work"/*.log; do echo "--- $f"; tail -20 "$f"; done
  exit 1
}
export HAUL_UNIXBUS_DIR=$work/unixbus
domain=$((RANDOM % 200 + 1))
command_port=$((20000 + RANDOM % 20000))
# Timeouts that tolerate a loaded host: on a busy 2-core machine a process is sometimes not
# scheduled for 0.3 s, which the agents (heartbeat_timeout_s) and the controllers' watchdog
# rightly treat as a fault; faults are what the drills test, not this.
sed -e "s|../../deploy|$src/deploy|" -e "s|domain_id: 0|domain_id: $domain|" \
    -e "s|command_port: 1510|command_port: $command_port|" \
    -e "s|data_port: 1511|data_port: $((command_port + 1))|" \
    -e "s|^    wheel_separation_m: 0.287|&\n    agent: {heartbeat_timeout_s: 1.5}|" \
    "$src/sim/scenarios/exp3_team.yaml" >"$work/team.yaml"
sed -e "s|watchdog_timeout_s: 0.5|watchdog_timeout_s: 2.0|" \
    "$src/sim/scenarios/$scenario.yaml" >"$work/scenario.yaml"

timeout 110 "$bin/sim/haul-sim" --config "$work/team.yaml" \
  --scenario "$work/scenario.yaml" --bus unixbus:haul-exp3 \
  --natnet-command-port $command_port --natnet-data-port $((command_port + 1)) \
  --truth "$work/truth.csv" --events-log "$work/events.txt" >"$work/sim.log" 2>&1 &
sim=$!
sleep 0.3
timeout 110 "$bin/mocap_bridge/haul-mocap-bridge" --config "$work/team.yaml" >"$work/bridge.log" 2>&1 &
for r in 1 2 3 4; do
  timeout 110 "$bin/robot_agent/haul-agent" --config "$work/team.yaml" --robot $r \
    >"$work/agent$r.log" 2>&1 &
done
status=0
timeout 100 "$bin/planner/haul-planner" --config "$work/team.yaml" --max-duration-s 90 \
  >"$work/planner.log" 2>&1 || status=$?
kill -INT $sim
wait $sim || true
grep -E "exit|summary" "$work/planner.log" || true
[[ $status -eq 0 ]] || fail "haul-planner exited $status"
tail -1 "$work/truth.csv" | awk -F, '{ d = sqrt(($2 - 3)^2 + $3^2);
  printf "sim_mission_test: payload ends at (%.4f, %.4f), %.4f m from the goal, t %.1f s\n", $2, $3, d, $1
  exit !(d < 0.05) }' || fail "the payload did not end at the goal"
if [[ $scenario == exp3_disturbance ]]; then
  grep -qF '"kind": "event", "type": "push", "dx_m": 0, "dy_m": 0.4' "$work/events.txt" ||
    fail "no push in the events log"
fi
echo "sim_mission_test: PASSED ($scenario)"
