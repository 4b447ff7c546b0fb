#!/usr/bin/env bash
# Cross-process test of haul-planner: the real planner against haul-fake-team (mocap and agents
# on DDS, kinematic robots) with haul's QoS profiles, on a random domain, inside a private
# network namespace with only loopback up when the test may make one. Three runs, each bounded
# by `timeout`:
#   goal      2 robots, 1 m: the payload reaches the goal and the planner exits 0
#   no_agent  robot 2's agent never starts: the planner exits 3 naming robot 2 within 10 s
#   no_body   robot 1's rigid body is not in the mocap stream: exit 3 naming it within 10 s
#   stall     mocap stops for 1 s mid-mission: every command is STOP from mocap_timeout_s plus
#             one tick on, the planner holds, resumes when frames return and reaches the goal
#   replan    3 robots, on_robot_loss: replan; robot 3's agent dies mid-mission: the others are
#             stopped within 200 ms, robot 3 gets no more commands, the two reach the goal
#   restart   the planner is stopped mid-mission (as systemd would restart it); a new one picks
#             up from the measured poses and reaches the goal
#   usage: planner_mission_test.sh HAUL_PLANNER HAUL_FAKE_TEAM PROFILES_XML
set -euo pipefail
planner=$1
team=$2
profiles=$(realpath "$3")

source "$(dirname "$0")/../lib/private_netns.sh"
haul_private_netns planner_mission_test "$@"

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
domain=$((RANDOM % 200 + 1))
fail() { echo "planner_mission_test: FAILED: $*"; exit 1; }

cat >"$work/team.yaml" <<YAML
team_name: pair
payload: {mocap_body: payload}
dds: {profiles_file: $profiles}
robots:
  - {id: 1, mocap_body: robot1, formation: {x_m: 0.5, y_m: 0.0},
     can: {interface: vcan0, left_node_id: 1, right_node_id: 2}}
  - {id: 2, mocap_body: robot2, formation: {x_m: -0.5, y_m: 0.0},
     can: {interface: vcan0, left_node_id: 3, right_node_id: 4}}
planner:
  steps: 5
  step_time_s: 1.5
  goal: [1.0, 0.0, 0.0]
  goal_tolerance_m: 0.02
  start_timeout_s: 3.0
  goal_hold_s: 0.3
YAML

# run NAME TEAM_ARGS...: the fake team (on $team_file) in the background, the planner (on
# $planner_file) in the foreground; sets rc (the planner's exit status) and elapsed (s).
run() {
  local name=$1
  shift
  timeout 60 "$team" --config "$work/$team_file" --domain "$domain" --duration-s 55 "$@" \
    >"$work/$name.team.log" 2>&1 &
  local team_pid=$!
  local start=$SECONDS
  rc=0
  timeout 60 "$planner" --config "$work/$planner_file" --domain "$domain" \
    --max-duration-s 45 --summary-json "$work/$name.summary.json" >"$work/$name.planner.log" 2>&1 ||
    rc=$?
  elapsed=$((SECONDS - start))
  sleep 0.3  # the team integrates the last STOP commands
  kill -TERM "$team_pid" 2>/dev/null || true
  wait "$team_pid" || true
  echo "--- $name: planner exit $rc after ${elapsed} s"
  cat "$work/$name.planner.log"
  grep -v ": t " "$work/$name.team.log" || true
  domain=$((domain % 200 + 1))  # a fresh domain per run: no late samples from the last one
}

planner_file=team.yaml
team_file=team.yaml
# expect_at_goal NAME: the fake team's final payload is within 3 cm of the goal.
expect_at_goal() {
  local d
  d=$(sed -n 's/.*final payload .* \([0-9.]*\) m from the goal/\1/p' "$work/$1.team.log")
  awk -v d="$d" 'BEGIN { exit !(d != "" && d <= 0.03) }' || fail "$1: payload ends $d m from the goal"
}

run goal
[[ $rc -eq 0 ]] || fail "goal: planner exited $rc, expected 0"
grep -q "haul-planner: command writer QoS: best_effort, keep_last 1, deadline 0.1 s, liveliness manual_by_topic lease 0.5 s" \
  "$work/goal.planner.log" || fail "goal: the XML profile was not applied to the command writer"
grep -q "haul-planner: exit 0: goal reached" "$work/goal.planner.log" || fail "goal: no exit line"
# The timing summary as data: ticks at about 50 Hz, solves, the exit code.
python3 - "$work/goal.summary.json" <<'PY' || fail "goal: bad timing summary $(cat "$work/goal.summary.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["exit"] == 0, s
assert s["ticks"] > 0 and s["solves"] > 0, s
assert 40 <= s["ticks"] / s["wall_s"] <= 60, s
assert 0 < s["tick_ms"]["median"] <= s["tick_ms"]["p99"] <= s["tick_ms"]["max"], s
PY
expect_at_goal goal

run no_agent --no-agent 2
[[ $rc -eq 3 ]] || fail "no_agent: planner exited $rc, expected 3"
grep -q "haul-planner: exit 3: team not ready after 3.[0-9] s (start_timeout_s 3.0); robot 2: no RobotStatus received (is its haul-agent running?)" \
  "$work/no_agent.planner.log" || fail "no_agent: the exit line does not name robot 2"
[[ $elapsed -le 10 ]] || fail "no_agent: took ${elapsed} s"

run no_body --hide-body robot1
[[ $rc -eq 3 ]] || fail "no_body: planner exited $rc, expected 3"
grep -q "haul-planner: exit 3: team not ready after 3.[0-9] s (start_timeout_s 3.0); mocap bodies not tracked: robot1$" \
  "$work/no_body.planner.log" || fail "no_body: the exit line does not name body robot1"
[[ $elapsed -le 10 ]] || fail "no_body: took ${elapsed} s"

run stall --stall-at-s 1.5 --stall-for-s 1.0
[[ $rc -eq 0 ]] || fail "stall: planner exited $rc, expected 0"
grep -q "running -> hold: mocap stalled: last frame" "$work/stall.planner.log" ||
  fail "stall: the planner did not hold"
grep -q "hold -> running: fresh mocap frame" "$work/stall.planner.log" ||
  fail "stall: the planner did not resume"
last=$(sed -n 's/.*last moving command \(-\{0,1\}[0-9.]*\) s after the stall began.*/\1/p' \
  "$work/stall.team.log")
# mocap_timeout_s 0.1 + one tick 0.02 + loopback latency and the team's 10 ms step.
awk -v t="$last" 'BEGIN { exit !(t != "" && t <= 0.15) }' ||
  fail "stall: a moving command arrived $last s into the stall"
expect_at_goal stall

sed -e 's/team_name: pair/team_name: trio/' \
  -e 's/^  - {id: 2, mocap_body: robot2, formation: {x_m: -0.5, y_m: 0.0},/  - {id: 2, mocap_body: robot2, formation: {x_m: -0.5, y_m: 0.3},/' \
  -e 's/^  - {id: 1, mocap_body: robot1, formation: {x_m: 0.5, y_m: 0.0},/  - {id: 1, mocap_body: robot1, formation: {x_m: 0.5, y_m: 0.3},/' \
  -e 's/^planner:/  - {id: 3, mocap_body: robot3, formation: auto,\n     can: {interface: vcan0, left_node_id: 5, right_node_id: 6}}\nplanner:\n  on_robot_loss: replan\n  robot_status_timeout_s: 0.15/' \
  "$work/team.yaml" >"$work/team3.yaml"
# The fake team needs where robot 3 really stands; the planner measures it (formation: auto).
sed 's/robot3, formation: auto/robot3, formation: {x_m: 0.0, y_m: -0.6}/' "$work/team3.yaml" \
  >"$work/team3_world.yaml"
planner_file=team3.yaml
team_file=team3_world.yaml
run replan --lose-agent 3 --lose-at-s 2.0
[[ $rc -eq 0 ]] || fail "replan: planner exited $rc, expected 0"
grep -q "running -> recover: robot lost: robot 3: no RobotStatus for 0.1" \
  "$work/replan.planner.log" || fail "replan: the loss of robot 3 was not reported"
grep -q "recover -> running: formation robot 1 (0.500, 0.300), robot 2 (-0.500, 0.300);" \
  "$work/replan.planner.log" || fail "replan: the remaining formation was not re-measured"
stop=$(sed -n 's/.*every other robot commanded STOP \([0-9.]*\) s after the loss.*/\1/p' \
  "$work/replan.team.log")
awk -v t="$stop" 'BEGIN { exit !(t != "" && t <= 0.2) }' ||
  fail "replan: the team was stopped $stop s after the loss"
grep -q "loss: 0 commands to the lost robot 3" "$work/replan.team.log" ||
  fail "replan: the lost robot still got commands"
expect_at_goal replan

# restart: one fake team, two planners one after the other.
timeout 60 "$team" --config "$work/team.yaml" --domain "$domain" --duration-s 55 \
  >"$work/restart.team.log" 2>&1 &
team_pid=$!
rc1=0
timeout 30 "$planner" --config "$work/team.yaml" --domain "$domain" --max-duration-s 3.5 \
  >"$work/restart1.planner.log" 2>&1 || rc1=$?
rc2=0
timeout 30 "$planner" --config "$work/team.yaml" --domain "$domain" --max-duration-s 25 \
  >"$work/restart2.planner.log" 2>&1 || rc2=$?
sleep 0.3
kill -TERM "$team_pid" 2>/dev/null || true
wait "$team_pid" || true
echo "--- restart: first planner exit $rc1, second $rc2"
cat "$work/restart1.planner.log" "$work/restart2.planner.log"
grep -v ": t " "$work/restart.team.log" || true
[[ $rc1 -eq 1 ]] || fail "restart: the first planner exited $rc1, expected 1 (time limit)"
[[ $rc2 -eq 0 ]] || fail "restart: the second planner exited $rc2, expected 0"
grep -q "check_formation -> running: .* planning from (0\.[1-9]" "$work/restart2.planner.log" ||
  fail "restart: the second planner did not start from the payload's measured pose"
expect_at_goal restart
echo "planner_mission_test: PASSED"
