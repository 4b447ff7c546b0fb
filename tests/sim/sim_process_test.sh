#!/usr/bin/env bash
# Cross-process test of haul-sim: the simulator plays two robots' ODrive controllers on a
# userspace CAN bus (unixbus) and serves NatNet on 127.0.0.1; the real haul-mocap-bridge decodes
# its stream (--decode), and haul-sim-peer plays one robot's agent on the bus. Checks:
#   1. the decoded frames hold the scenario's start poses, in Motive's y-up frame;
#   2. the start sequence is answered (heartbeats report closed-loop control);
#   3. Set_Input_Vel on the bus moves that robot (truth CSV), along its heading, not the other;
#   4. when the peer falls silent the controllers' own watchdog stops the wheels (events log,
#      truth CSV), and the scheduled controller_error and mocap_dropout show in the log and the
#      frame trace;
#   5. SIGTERM ends it with status 0 and its files flushed; a scheduled CAN flood sends its
#      frames; (in the namespace) frames streamed to a multicast group reach the bridge.
# It stops by itself within 25 s. When it may, it runs in a private network namespace with only
# loopback up, so no traffic leaves the machine.
#   usage: sim_process_test.sh HAUL_SIM HAUL_MOCAP_BRIDGE HAUL_SIM_PEER [BUS]
#   BUS: unixbus:simtest by default; socketcan:vcan0 under tests/vcan/run_in_vcan.sh (which has
#   made the namespace with vcan0 already, so this script does not make another).
set -euo pipefail
sim_bin=$1
bridge_bin=$2
peer_bin=$3
bus=${4:-unixbus:simtest}

if [[ $bus == unixbus:* && "${HAUL_IN_NETNS:-}" != 1 ]] && unshare -n true 2>/dev/null; then
  export HAUL_IN_NETNS=1
  exec unshare -n bash "$0" "$@"
fi
if [[ "${HAUL_IN_NETNS:-}" == 1 ]]; then
  ip link set lo up
  echo "sim_process_test: running in a private network namespace (loopback only), bus $bus"
else
  echo "sim_process_test: on this host's (or run_in_vcan.sh's) network, bus $bus"
fi

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
fail() {
  echo "sim_process_test: FAILED: $*"
  for f in sim bridge peer; do echo "--- $f"; cat "$work/$f.log" 2>/dev/null || true; done
  echo "--- events"; cat "$work/events.log" 2>/dev/null || true
  exit 1
}
export HAUL_UNIXBUS_DIR=$work/unixbus
command_port=$((20000 + RANDOM % 20000))
data_port=$((command_port + 1))

cat >"$work/team.yaml" <<YAML
team_name: sim-test
payload: {mocap_body: payload}
mocap: {server_address: 127.0.0.1, local_address: 127.0.0.1, command_port: $command_port,
        data_port: $data_port, stream_timeout_s: 2.0}
robots:
  - {id: 1, mocap_body: robot1, formation: {x_m: 1, y_m: 0.5},
     can: {interface: unixbus:simtest, left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: robot2, formation: {x_m: -1, y_m: 0.5},
     can: {interface: unixbus:simtest, left_node_id: 3, right_node_id: 4}}
planner: {goal: [3, 0, 0]}
YAML
cat >"$work/scenario.yaml" <<YAML
start: [0.5, -0.25, 0.3]
mocap: {rate_hz: 120, up_axis: y, natnet_version: '4.1', payload_height_m: 0.25}
motors: {lag_s: 0.02, vel_ramp_rev_s2: 20, watchdog_timeout_s: 0.5}
events:
  - {time_s: 1.0, type: controller_error, robot: 2, side: left, axis_error: 256}
  - {time_s: 8.0, type: mocap_dropout, duration_s: 0.5}
  - {time_s: 6.0, type: can_flood, rate_hz: 2000, duration_s: 0.5}
YAML

# --- 0. bad arguments and bad files: exit 2, naming the flag or the key -----------------------
set +e
"$sim_bin" --config "$work/team.yaml" --scenario "$work/scenario.yaml" --bus unixbus:x --speed 2 \
  >/dev/null 2>"$work/bad.log"
[[ $? -eq 2 ]] && grep -q "unknown flag '--speed'" "$work/bad.log" || fail "unknown flag: $(cat "$work/bad.log")"
"$sim_bin" --config "$work/team.yaml" --scenario "$work/scenario.yaml" --bus unixbus:x \
  --duration-s soon >/dev/null 2>"$work/bad.log"
[[ $? -eq 2 ]] && grep -qF -- "--duration-s: expected a number in 0.001..1e+07 s, got 'soon'" "$work/bad.log" ||
  fail "bad value: $(cat "$work/bad.log")"
echo "start: [0, 0, 0]
motors: {watchdog_timeout_s: -1}" >"$work/bad.yaml"
"$sim_bin" --config "$work/team.yaml" --scenario "$work/bad.yaml" --bus unixbus:x \
  >/dev/null 2>"$work/bad.log"
[[ $? -eq 2 ]] && grep -q "bad.yaml: motors.watchdog_timeout_s" "$work/bad.log" || fail "bad scenario: $(cat "$work/bad.log")"
set -e
# SIGTERM: exit 0 with the files flushed.
"$sim_bin" --config "$work/team.yaml" --scenario "$work/scenario.yaml" --bus unixbus:term \
  --natnet-command-port $command_port --truth "$work/term.csv" >"$work/term.out" 2>&1 &
term=$!
# Running before the signal: under user-mode Linux start-up alone can take longer than a fixed
# sleep, and a SIGTERM before the handler is installed kills it (exit 143). The plan is printed
# once the loop is about to start; then half a second of rows, flushed only by the signal.
for _ in $(seq 1 100); do
  grep -q "haul-sim: scenario" "$work/term.out" 2>/dev/null && break
  sleep 0.1
done
sleep 0.5
kill -TERM $term
wait $term || fail "haul-sim exited $? on SIGTERM"
[[ $(wc -l <"$work/term.csv") -gt 10 ]] || fail "truth not flushed on SIGTERM"
"$sim_bin" --help | grep -q "usage: haul-sim" || fail "--help"

timeout 25 "$sim_bin" --config "$work/team.yaml" --scenario "$work/scenario.yaml" \
  --bus "$bus" --natnet-address 127.0.0.1 --natnet-command-port $command_port \
  --natnet-data-port $data_port --truth "$work/truth.csv" --events-log "$work/events.log" \
  --mocap-trace "$work/trace.csv" --duration-s 10 >"$work/sim.log" 2>&1 &
sim=$!
sleep 0.3
timeout 15 "$bridge_bin" --config "$work/team.yaml" --source natnet:unicast:127.0.0.1 --decode \
  --max-frames 120 >"$work/decode.jsonl" 2>"$work/bridge.log" &
bridge=$!
# The peer starts once the bridge has its frames, so that every frame decoded is a start pose.
wait "$bridge" || fail "haul-mocap-bridge exited with status $?"
timeout 10 "$peer_bin" --bus "$bus" --left 1 --right 2 --rev-s 1 --seconds 2 \
  >"$work/peer.log" 2>&1 || fail "haul-sim-peer: no closed-loop heartbeat from nodes 1 and 2"
wait "$sim" || fail "haul-sim exited with status $?"
cat "$work/sim.log" "$work/peer.log"

# --- 1. the bridge's decoder sees the start poses in Motive's frame (y up, z = -y_W); names ---
# are "" in the frames before MODELDEF is answered, as with Motive
grep -q "playing 4 ODrive axes" "$work/sim.log" || fail "haul-sim did not say what it plays"
[[ $(wc -l <"$work/decode.jsonl") -eq 120 ]] || fail "the bridge decoded $(wc -l <"$work/decode.jsonl") frames, expected 120"
jq -e -s '
  def near(a; b): ((a - b) | fabs) < 1e-5;
  map(select(.bodies[0].name != "")) as $start |
  ($start | length) > 60 and
  all($start[];
    [.bodies[].name] == ["payload", "robot1", "robot2"] and all(.bodies[]; .valid) and
    near(.bodies[0].x; 0.5) and near(.bodies[0].y; 0.25) and near(.bodies[0].z; 0.25) and
    near(.bodies[0].qy; 0.14943813) and near(.bodies[0].qw; 0.98877108) and
    near(.bodies[1].x; 1.3075760) and near(.bodies[1].z; -0.5231878) and
    near(.bodies[1].qy; 0.14943813))' "$work/decode.jsonl" >/dev/null \
  || fail "decoded frames do not hold the start poses: $(head -1 "$work/decode.jsonl")"

# --- 2./3. Set_Input_Vel (2 pi rad/s at the wheel, 0.207 m/s) for 2 s, held 0.5 s more until
# the watchdog: about 0.52 m along the heading; robot 2 stays ----------------------------------
col() { head -1 "$work/truth.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
x1=$(col r1_x_m); y1=$(col r1_y_m); x2=$(col r2_x_m); l1=$(col r1_left_radps)
awk -F, -v x1="$x1" -v y1="$y1" -v x2="$x2" -v l1="$l1" '
  NR == 2 { sx = $x1; sy = $y1; s2 = $x2 }
  NR > 1 { if ($l1 > max) max = $l1; last = $l1; ex = $x1; ey = $y1; e2 = $x2; rows++ }
  END {
    d = sqrt((ex - sx)^2 + (ey - sy)^2); dir = atan2(ey - sy, ex - sx)
    printf "sim_process_test: robot 1 moved %.3f m at heading %.3f rad, peak wheel %.2f rad/s, last %.2f; robot 2 moved %.6f m; %d rows\n", d, dir, max, last, e2 - s2, rows
    exit !(d > 0.45 && d < 0.58 && (dir - 0.3)^2 < 0.01 && max > 6 && last == 0 && (e2 - s2)^2 < 1e-12 && rows > 450)
  }' "$work/truth.csv" || fail "the truth CSV does not show robot 1 driven by Set_Input_Vel and stopped"

# --- 4. the controllers' watchdog, the scheduled error and the dropout ----------------------
# The events log is JSON lines (sim/include/haul/sim/events_log.h).
for pattern in '"kind": "axis_state", "robot": 1, "side": "left", "node": 1, "state": "closed_loop_control", "previous": "idle"' \
               '"kind": "watchdog_expired", "robot": 1, "side": "left", "node": 1, "timeout_s": 0.5' \
               '"kind": "watchdog_expired", "robot": 1, "side": "right", "node": 2, "timeout_s": 0.5' \
               '"kind": "axis_error", "robot": 2, "side": "left", "node": 3, "axis_error": "0x00000100"' \
               '"kind": "event", "type": "mocap_dropout", "duration_s": 0.5' \
               '"kind": "event_end", "type": "mocap_dropout"'; do
  grep -qF "$pattern" "$work/events.log" || fail "events log lacks '$pattern'"
done
python3 -c 'import json, sys; [json.loads(l) for l in open(sys.argv[1])]' "$work/events.log" ||
  fail "the events log is not one JSON object per line"
head -1 "$work/events.log" | grep -Eq '^\{"t_s": 0\.000, "kind": "start", "wall_ns": [0-9]{19}\}$' ||
  fail "the events log does not start with time 0 on the wall clock"
grep -q "flood 1000," "$work/sim.log" || fail "the flood did not send 1000 frames"
head -1 "$work/trace.csv" | grep -qx "frame_number,send_wall_ns" || fail "trace header"
awk -F, 'NR > 1 && $1 > 960 && $1 <= 1020 { bad++ } NR > 1 { n++ }
  END { exit !(bad == 0 && n > 1100) }' "$work/trace.csv" \
  || fail "the frame trace shows frames during the dropout, or too few frames"
# --- 5. multicast (needs the namespace's loopback route): the bridge joins the group ---------
if [[ "${HAUL_IN_NETNS:-}" == 1 && $bus == unixbus:* ]]; then
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
  sed -i "s|data_port: $data_port,|data_port: $data_port, multicast_group: 239.255.42.99,|" "$work/team.yaml"
  timeout 10 "$sim_bin" --config "$work/team.yaml" --scenario "$work/scenario.yaml" \
    --bus unixbus:simtest-mc --natnet-command-port $command_port --natnet-data-port $data_port \
    --natnet-multicast 239.255.42.99 --duration-s 3 >"$work/sim_mc.log" 2>&1 &
  sleep 0.3
  timeout 8 "$bridge_bin" --config "$work/team.yaml" --source natnet:multicast --decode \
    --max-frames 30 >"$work/decode_mc.jsonl" 2>"$work/bridge.log" || fail "multicast bridge"
  wait
  jq -e -s 'length == 30 and all(.[]; (.bodies[0].x - 0.5 | fabs) < 1e-5)' "$work/decode_mc.jsonl" \
    >/dev/null || fail "multicast frames: $(head -1 "$work/decode_mc.jsonl")"
  echo "sim_process_test: multicast: 30 frames decoded from 239.255.42.99"
fi
echo "sim_process_test: PASSED"
