#!/usr/bin/env bash
# haul-mocap-bridge's command line: unknown flags and bad values exit 2 with a message that
# names them; a CSV replay decodes to the contract's JSON lines.
#   usage: mocap_cli_test.sh BRIDGE
set -uo pipefail
bridge=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
team=$work/team.yaml
cat >"$team" <<YAML
payload: {mocap_body: payload}
robots:
  - {id: 1, mocap_body: robot1, formation: auto, can: {left_node_id: 1, right_node_id: 2}}
planner: {goal: [5, 3, 0]}
mocap: {up_axis: q}
YAML
fail() { echo "mocap_cli_test: FAILED: $*"; exit 1; }

expect() {  # expect STATUS MESSAGE ARGS...: exit status and the first stderr line
  local status=$1 message=$2
  shift 2
  timeout 10 "$bridge" "$@" >"$work/out" 2>"$work/err"
  local got=$?
  [[ $got -eq $status ]] || fail "$*: exit $got, expected $status ($(head -1 "$work/err"))"
  [[ "$(head -1 "$work/err")" == "$message" ]] || fail "$*: said '$(head -1 "$work/err")', expected '$message'"
}

expect 2 "haul-mocap-bridge: unknown flag '--bogus'" --bogus
expect 2 "haul-mocap-bridge: --speed: expected a number in 0..1000, got 'fast'" --decode --speed fast
expect 2 "haul-mocap-bridge: exit 2: --source: expected natnet:multicast, natnet:unicast[:HOST], pcap:FILE or csv:FILE, got 'udp:1511'" --decode --source udp:1511
expect 2 "haul-mocap-bridge: --up-axis: expected y or z, got 'x'" --decode --up-axis x
expect 2 "haul-mocap-bridge: --natnet-version: natnet version: expected auto or 3.x / 4.x (such as 4.1), got '2.9'" --decode --natnet-version 2.9
expect 2 "haul-mocap-bridge: --data-port: expected a whole number in 1..65535, got '0'" --decode --data-port 0
expect 2 "haul-mocap-bridge: --command-port: expected a whole number in 1..65535, got '1510.5'" --decode --command-port 1510.5
expect 2 "haul-mocap-bridge: --max-frames: expected a whole number in 0..1e+12 frames, got '-1'" --decode --max-frames -1
expect 2 "haul-mocap-bridge: exit 2: --command-port and --data-port: expected two different ports, both are 1511" --decode --command-port 1511
expect 2 "haul-mocap-bridge: exit 2: --config is required to publish (or --decode)" --source csv:x.csv
expect 2 "haul-mocap-bridge: --config: missing value (FILE)" --config
expect 2 "haul-mocap-bridge: exit 2: /nonexistent/team.yaml: cannot open file (does it exist and is it readable?)" --config /nonexistent/team.yaml
expect 2 "haul-mocap-bridge: exit 2: $team: mocap.up_axis: expected y or z, got q" --config "$team"
sed -i 's/up_axis: q/up_axis: y/' "$team"
expect 1 "haul-mocap-bridge: exit 1: $work/missing.csv: cannot open file (does it exist and is it readable?)" --decode --source "csv:$work/missing.csv"
timeout 10 "$bridge" --help | grep -q "natnet:unicast\[:HOST\]" || fail "--help does not document the sources"

cat >"$work/poses.csv" <<CSV
frame_number,timestamp_s,id,name,x,y,z,qx,qy,qz,qw,error,valid
5,0.01,1,payload,1.25,0.5,-2,0,0.5,0,0.8660254,0.001,true
5,0.01,2,robot1,4,5,6,0,0,0,1,0.001,false
6,0.02,1,payload,1.5,0.5,-2,0,0.5,0,0.8660254,0.001,1
CSV
timeout 10 "$bridge" --config "$team" --source "csv:$work/poses.csv" --decode --speed 0 \
  >"$work/out" 2>"$work/err" || fail "csv --decode: $(cat "$work/err")"
expected='{"frame_number": 5, "timestamp_s": 0.01, "bodies": [{"id": 1, "name": "payload", "x": 1.25, "y": 0.5, "z": -2, "qx": 0, "qy": 0.5, "qz": 0, "qw": 0.8660254, "error": 0.001, "valid": true}, {"id": 2, "name": "robot1", "x": 4, "y": 5, "z": 6, "qx": 0, "qy": 0, "qz": 0, "qw": 1, "error": 0.001, "valid": false}]}'
[[ "$(head -1 "$work/out")" == "$expected" ]] || fail "csv --decode printed $(head -1 "$work/out")"
[[ $(wc -l <"$work/out") -eq 2 ]] || fail "csv --decode printed $(wc -l <"$work/out") lines, expected 2"
echo "mocap_cli_test: PASSED"
