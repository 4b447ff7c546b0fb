#!/usr/bin/env bash
# Cross-process test of haul-mocap-bridge: a NatNet capture written by the test (a real pcap,
# Ethernet / IPv4 / UDP headers, libpcap's pcap_dump) is
#   1. decoded with `--source pcap:FILE --decode`, and the JSON lines checked field by field;
#   2. served over UDP on 127.0.0.1 by haul-natnet-replay (CONNECT / SERVERINFO / MODELDEF /
#      keep-alive, then the frames at their recorded 120 Hz), received by the bridge in unicast
#      mode, published on DDS, and every pose received by haul-mocap-listen checked against the
#      values the capture was made from (haul's z-up frame); when the replay ends, the reader
#      must see the deadline missed and the writer's liveliness lost.
# It stops by itself within 30 s. When it may (root or user namespaces), it runs inside a
# private network namespace with only loopback up, so no traffic leaves the machine.
#   usage: mocap_replay_test.sh BRIDGE REPLAY MAKE_CAPTURE LISTEN PROFILES_XML [NATNET_VERSION]
#                               [unicast|multicast]
#   (the paths of haul-mocap-bridge, haul-natnet-replay, haul-mocap-make-capture and
#   haul-mocap-listen; NATNET_VERSION of the capture, 4.1 by default; multicast sends the
#   frames to 239.255.42.99 on loopback, which needs the private namespace: exit 77 = skipped)
set -euo pipefail
bridge_bin=$1
replay_bin=$2
make_capture_bin=$3
listen_bin=$4
profiles=$5
version=${6:-4.1}
mode=${7:-unicast}

source "$(dirname "$0")/../lib/private_netns.sh"
haul_private_netns mocap_replay_test "$@"
if haul_in_private_netns; then
  if [[ $mode == multicast ]]; then
    ip link set lo multicast on
    ip route add 224.0.0.0/4 dev lo
  fi
else
  [[ $mode == unicast ]] || { echo "mocap_replay_test: SKIPPED: multicast needs the namespace"; exit 77; }
fi

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "mocap_replay_test: FAILED: $*"; exit 1; }
domain=$((RANDOM % 200 + 1))          # a domain of its own: concurrent runs do not cross-talk
command_port=$((20000 + RANDOM % 20000))
data_port=$((command_port + 1))
frames=480                            # 4 s at 120 Hz

cat >"$work/team.yaml" <<YAML
team_name: mocap-test
payload: {mocap_body: payload}
dds: {domain_id: $domain, profiles_file: $profiles}
mocap: {server_address: 127.0.0.1, local_address: 127.0.0.1, command_port: $command_port,
        data_port: $data_port, stream_timeout_s: 2.0}
robots:
  - {id: 1, mocap_body: robot1, formation: {x_m: 1, y_m: 1}, can: {left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: robot2, formation: {x_m: -1, y_m: 1}, can: {left_node_id: 3, right_node_id: 4}}
planner: {goal: [5, 3, 0]}
YAML

"$make_capture_bin" --out "$work/capture.pcap" --frames $frames \
  --natnet-version "$version" --command-port $command_port --data-port $data_port

# --- 1. --decode: one JSON line per frame, values as Motive sent them ------------------------
timeout 20 "$bridge_bin" --config "$work/team.yaml" --source "pcap:$work/capture.pcap" \
  --decode --speed 0 >"$work/decode.jsonl" 2>"$work/decode.log" || { cat "$work/decode.log"; fail "--decode exited with an error"; }
[[ $(wc -l <"$work/decode.jsonl") -eq $frames ]] || fail "--decode printed $(wc -l <"$work/decode.jsonl") lines, expected $frames"
jq -e -s --argjson n $frames '
  length == $n and
  all(.[]; keys_unsorted == ["frame_number", "timestamp_s", "bodies"] and
           (.bodies | length) == 4 and
           all(.bodies[]; keys_unsorted == ["id", "name", "x", "y", "z", "qx", "qy", "qz", "qw",
                                           "error", "valid"])) and
  .[0].frame_number == 1000 and .[0].timestamp_s == 0 and
  ([.[].frame_number] == [range(1000; 1000 + $n)])' "$work/decode.jsonl" >/dev/null \
  || fail "--decode lines do not have the contract's fields and frame numbers"
line() { sed -n "$(($1 + 1))p" "$work/decode.jsonl"; }
check() {  # check K JQ-EXPRESSION: the expression holds for frame 1000+K
  echo "$(line "$1")" | jq -e "$2" >/dev/null || fail "frame $((1000 + $1)): expected $2, got $(line "$1")"
}
check 10 '.frame_number == 1010 and .timestamp_s == (10 / 120)'
check 10 '.bodies[0] | .id == 1 and .name == "payload" and .x == 1.1 and .y == 0.25 and .z == -2'
check 10 '.bodies[0] | .qx == 0 and .qy == 0.049979165 and .qz == 0 and .qw == 0.99875027'
check 10 '.bodies[0] | .error == 0.0005 and .valid == true'
check 10 '.bodies[1] | .id == 2 and .name == "robot1" and .x == 2 and .y == 0.1 and .z == -1 and .qw == 1'
check 15 '.bodies[2] | .id == 3 and .name == "robot2" and .x == 9 and .y == 9 and .z == 9 and .valid == false'
check 16 '.bodies[2] | .id == 3 and .x == -1 and .y == 0.1 and .z == 3 and .valid == true'
check 16 '.bodies[3] | .id == 9 and .name == "chair" and .x == 5 and .valid == true'
echo "mocap_replay_test: --decode: $frames lines, every field as expected"

# --- 2. the real UDP path: replay server -> bridge (unicast) -> DDS -> listener ---------------
timeout 30 "$listen_bin" --profiles "$profiles" --domain $domain --count 200 \
  --timeout-s 25 --expect-stall >"$work/listen.log" 2>&1 &
listener=$!
if [[ $mode == multicast ]]; then
  source_spec=natnet:multicast
  replay_extra=(--multicast 239.255.42.99)
else
  source_spec=natnet:unicast:127.0.0.1
  replay_extra=()
fi
timeout 30 "$bridge_bin" --config "$work/team.yaml" --source $source_spec \
  >"$work/bridge.log" 2>&1 &
bridge=$!
sleep 1.5  # DDS discovery between bridge and listener before the first frame
status=0
timeout 25 "$replay_bin" --pcap "$work/capture.pcap" --bind 127.0.0.1 \
  --command-port $command_port --data-port $data_port --wait-client-s 10 "${replay_extra[@]}" \
  >"$work/replay.log" 2>&1 || status=$?
wait "$listener" || status=$?
kill -TERM "$bridge" 2>/dev/null || true
wait "$bridge" || status=$?

for f in replay bridge; do echo "--- $f"; cat "$work/$f.log"; done
echo "--- listen (first lines)"; head -12 "$work/listen.log"; grep "^listen:" "$work/listen.log"
[[ $status -eq 0 ]] || fail "a process exited with status $status"

grep -q "listen: reader QoS: best_effort, keep_last 1, deadline 0.05 s" "$work/listen.log" \
  || fail "the mocap_frame reader profile was not applied"
grep -q "mocap frame writer QoS: best_effort, keep_last 1, deadline 0.05 s" "$work/bridge.log" \
  || fail "the mocap_frame writer profile was not applied"
# When the frames stop (the replay ended) the bridge writes nothing more, not a stale frame:
# the reader sees the deadline missed and the writer's liveliness lost while the bridge runs.
grep -q "listen: deadline missed" "$work/listen.log" || fail "the reader saw no deadline missed"
grep -q "listen: writer not alive" "$work/listen.log" || fail "the reader saw the writer alive"
grep -q "server Motive speaks NatNet $version" "$work/bridge.log" \
  || fail "the bridge did not learn the NatNet version from SERVERINFO"
[[ $(grep -c "rigid body 'chair' (id 9) is not in the team config" "$work/bridge.log") -eq 1 ]] \
  || fail "the unknown body 'chair' was not warned about exactly once"
grep -q "latency packet received to DDS write: median" "$work/bridge.log" \
  || fail "the bridge did not report its latency"

# Every pose the listener got must be the capture's, converted to z up:
#   payload (1 + 0.01k, 2, 0.25) yaw wrap(0.01k); robot1 (2, 1, 0.1) yaw 0;
#   robot2 (-1, -3, 0.1) yaw 0, except k % 10 == 5: invalid with a zero pose (never 9, 9, 9).
awk '
  function abs(v) { return v < 0 ? -v : v }
  function wrap(a) { while (a >= 3.14159265358979) a -= 6.28318530717959; return a }
  function near(a, b) { return abs(a - b) < 1e-5 }
  $1 == "frame" && $4 == "id" {
    k = $2 - 1000; name = $3; valid = $7; x = $9; y = $11; z = $13; yaw = $15
    if (name == "chair") { print "chair was published"; bad++ }
    if (name == "payload") {
      n++
      if (!(valid == 1 && near(x, 1 + 0.01 * k) && near(y, 2) && near(z, 0.25) && near(yaw, wrap(0.01 * k)))) { print "bad payload: " $0; bad++ }
    }
    if (name == "robot1" && !(valid == 1 && near(x, 2) && near(y, 1) && near(z, 0.1) && near(yaw, 0))) { print "bad robot1: " $0; bad++ }
    if (name == "robot2") {
      if (k % 10 == 5) { ok = valid == 0 && x == 0 && y == 0 && z == 0; invalid++ }
      else { ok = valid == 1 && near(x, -1) && near(y, -3) && near(z, 0.1) }
      if (!ok) { print "bad robot2: " $0; bad++ }
    }
  }
  END {
    printf "mocap_replay_test: %d frames checked, %d with robot2 untracked, %d bad\n", n, invalid, bad
    exit (bad > 0 || n < 200 || invalid < 10)
  }' "$work/listen.log" || fail "poses on DDS differ from the capture"
echo "mocap_replay_test: PASSED"
