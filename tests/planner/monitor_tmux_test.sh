#!/usr/bin/env bash
# haul-monitor in a real terminal: a short mission (haul-planner and haul-fake-team over DDS,
# two robots, 1 m) with haul-monitor running in a detached tmux session (160x50). Two captures
# of the pane, 2 s apart while the team drives, must show the plan (running, step, solve time),
# the payload pose, the mocap rate and both robots' rows (active, command age, wheel speeds),
# and the payload pose must have changed between them; then 'q' must end the monitor with exit
# status 0. Before that, bad flags (--domain 1.5 among them) must exit 2 naming flag and value.
# Inside a private network namespace when the test may make one.
#   usage: monitor_tmux_test.sh HAUL_PLANNER HAUL_FAKE_TEAM HAUL_MONITOR PROFILES_XML
set -euo pipefail
planner=$1
team=$2
monitor=$3
profiles=$(realpath "$4")

source "$(dirname "$0")/../lib/private_netns.sh"
source "$(dirname "$0")/../lib/monitor_tmux.sh"
haul_private_netns monitor_tmux_test "$@"

work=$(mktemp -d)
trap 'monitor_stop; kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
domain=$((RANDOM % 200 + 1))
fail() {
  echo "monitor_tmux_test: FAILED: $*"
  for f in "$work"/screen*.txt "$work"/*.log; do [[ -f $f ]] && { echo "--- $f"; cat "$f"; }; done
  exit 1
}

cat >"$work/team.yaml" <<YAML
team_name: pair
payload: {mocap_body: payload}
dds: {profiles_file: $profiles}
robots:
  - {id: 1, mocap_body: robot1, formation: {x_m: 0.5, y_m: 0.0},
     can: {interface: vcan0, left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: robot2, formation: {x_m: -0.5, y_m: 0.0},
     can: {interface: vcan0, left_node_id: 3, right_node_id: 4}}
planner: {steps: 5, step_time_s: 1.5, goal: [1.0, 0.0, 0.0], goal_tolerance_m: 0.02,
          start_timeout_s: 5.0}
YAML

# Bad arguments: exit 2 naming the flag and the value, before DDS starts. A fractional domain is
# refused as haul-planner refuses it (haul-monitor once truncated 1.5 to 1).
set +e
"$monitor" --config "$work/team.yaml" --domain 1.5 --once --plain >/dev/null 2>"$work/bad.log"
[[ $? -eq 2 ]] && grep -qF -- "--domain: expected a whole number in 0..232, got '1.5'" \
  "$work/bad.log" || fail "--domain 1.5 not refused: $(cat "$work/bad.log")"
"$monitor" --config "$work/team.yaml" --rate-hz fast --once --plain >/dev/null 2>"$work/bad.log"
[[ $? -eq 2 ]] && grep -qF -- "--rate-hz: expected a number in 0.5..30 Hz, got 'fast'" \
  "$work/bad.log" || fail "--rate-hz fast not refused: $(cat "$work/bad.log")"
"$monitor" --config "$work/team.yaml" --bogus >/dev/null 2>"$work/bad.log"
[[ $? -eq 2 ]] && grep -qF -- "unknown flag '--bogus'" "$work/bad.log" ||
  fail "--bogus not refused: $(cat "$work/bad.log")"
set -e
rm -f "$work/bad.log"

monitor_start "$work" "$monitor" --config "$work/team.yaml" --domain "$domain"
timeout 40 "$team" --config "$work/team.yaml" --domain "$domain" --duration-s 35 \
  >"$work/team.log" 2>&1 &
timeout 40 "$planner" --config "$work/team.yaml" --domain "$domain" --max-duration-s 30 \
  >"$work/planner.log" 2>&1 &
planner_pid=$!

# Until the planner runs (bounded), then two screens 2 s apart.
for _ in $(seq 50); do
  grep -q "check_formation -> running" "$work/planner.log" && break
  sleep 0.2
done
grep -q "check_formation -> running" "$work/planner.log" || fail "the planner never started running"
sleep 1.5
monitor_capture >"$work/screen1.txt"
sleep 2
monitor_capture >"$work/screen2.txt"

for n in 1 2; do
  s=$work/screen$n.txt
  grep -q "^haul-monitor: team pair, 2 robots, DDS domain $domain" "$s" || fail "screen $n: no title"
  grep -Eq "^PLAN     running  step [0-9]+/5  to goal [0-9.]+ m  solve [0-9.]+ ms" "$s" ||
    fail "screen $n: no running plan with its solve time"
  grep -Eq "^PAYLOAD  x [+-][0-9.]+ m  y [+-][0-9.]+ m  yaw" "$s" || fail "screen $n: no payload pose"
  grep -Eq "^MOCAP    bridge haul/mocap_frame: (9[0-9]|10[0-9]) Hz" "$s" ||
    fail "screen $n: no mocap rate near 100 Hz"
  for id in 1 2; do
    grep -Eq "^ +$id haul  active +[-a-z_,]+ +0\.[0-9]{3} s +(drive|pivot|stop) " "$s" ||
      fail "screen $n: no active row with a command age for robot $id"
  done
done
p1=$(grep "^PAYLOAD" "$work/screen1.txt")
p2=$(grep "^PAYLOAD" "$work/screen2.txt")
[[ $p1 != "$p2" ]] || fail "the payload pose did not change in 2 s: $p1"
s1=$(grep "^PLAN" "$work/screen1.txt")
s2=$(grep "^PLAN" "$work/screen2.txt")
[[ $s1 != "$s2" ]] || fail "the plan line did not change in 2 s: $s1"

monitor_quit || fail "q did not end haul-monitor with exit 0 within 3 s"
wait "$planner_pid" || true
echo "monitor_tmux_test: screen 2:"
cat "$work/screen2.txt" | sed '/^$/d'
echo "monitor_tmux_test: PASSED"
