#!/usr/bin/env bash
# ROS 2 wire compatibility: the real haul-planner (Fast DDS) against haul-cyclone-peer, ROS 2
# nodes played on Eclipse Cyclone DDS from the same ROS 2 IDL: two TurtleBot-like bases
# (geometry_msgs/Twist on rt/tb3_N/cmd_vel in, nav_msgs/Odometry on rt/tb3_N/odom out) and a
# mocap driver (geometry_msgs/PoseStamped on rt/mocap/<body>/pose). On a random domain, inside
# a private network namespace with only loopback up when the test may make one. Runs:
#   goal      the planner reaches the goal (exit 0) on the peer's poses and odometry; every
#             base got the planner's twists, moving ones and zero ones at the end
#   silence   robot 2's odometry stops mid-mission: the planner stops the team (exit 3 naming
#             rt/tb3_2/odom) and streams zero twists for goal_hold_s; the last twist is zero
#   stuck     robot 1 stops moving mid-mission but its odometry goes on: after the follow window
#             the planner stops the team (exit 3: it does not follow rt/tb3_1/cmd_vel)
#   names     the peer registers idlc's own type names ("geometry_msgs::msg::Twist"): nothing
#             matches, the planner hears no pose (exit 3) and the bases get no twist
#   usage: ros2_interop_test.sh HAUL_PLANNER HAUL_CYCLONE_PEER PROFILES_XML
set -euo pipefail
planner=$1
peer=$2
profiles=$(realpath "$3")

source "$(dirname "$0")/../lib/private_netns.sh"
haul_private_netns ros2_interop_test "$@"
# Cyclone DDS discovers over multicast, as on any robot LAN; a namespace's loopback has the
# MULTICAST flag off, and then a Cyclone participant that starts first is found only at its
# next unicast announcement, seconds later. Namespace-only: the host's lo is left alone.
if haul_in_private_netns; then ip link set lo multicast on; fi

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
domain=$((RANDOM % 200 + 1))
fail() { echo "ros2_interop_test: FAILED: $*"; exit 1; }

cat >"$work/team.yaml" <<YAML
team_name: ros2pair
payload: {mocap_body: payload}
dds: {profiles_file: $profiles}
mocap: {input: ros2, ros_namespace: mocap}
robots:
  - {id: 1, mocap_body: robot1, formation: {x_m: 0.5, y_m: 0.0}, interface: ros2,
     ros_namespace: tb3_1}
  - {id: 2, mocap_body: robot2, formation: {x_m: -0.5, y_m: 0.0}, interface: ros2,
     ros_namespace: tb3_2}
planner:
  steps: 5
  step_time_s: 1.5
  goal: [1.0, 0.4, 0.0]
  goal_tolerance_m: 0.02
  start_timeout_s: 4.0
  goal_hold_s: 0.3
YAML

# run NAME PEER_ARGS...: the peer in the background, the planner in the foreground; sets rc
# (the planner's exit status).
run() {
  local name=$1
  shift
  timeout 60 "$peer" --config "$work/team.yaml" --domain "$domain" --duration-s 50 "$@" \
    >"$work/$name.peer.log" 2>&1 &
  local peer_pid=$!
  local start=$SECONDS
  rc=0
  timeout 60 "$planner" --config "$work/team.yaml" --domain "$domain" --max-duration-s 40 \
    >"$work/$name.planner.log" 2>&1 || rc=$?
  sleep 0.5  # the last twists arrive and are counted
  kill -TERM "$peer_pid" 2>/dev/null || true
  wait "$peer_pid" || true
  echo "--- $name: planner exit $rc after $((SECONDS - start)) s"
  cat "$work/$name.planner.log"
  grep -v ": t " "$work/$name.peer.log" || true
  domain=$((domain % 200 + 1))
}

# robot_field NAME ID FIELD: a number from the peer's report line for robot ID.
robot_line() { grep "^cyclone-peer: robot $2 " "$work/$1.peer.log" || true; }
twists_of() { robot_line "$1" "$2" | sed -n 's/.*: \([0-9]*\) twists, .*/\1/p'; }
moving_of() { robot_line "$1" "$2" | sed -n 's/.* twists, \([0-9]*\) moving,.*/\1/p'; }

run goal
[[ $rc -eq 0 ]] || fail "goal: planner exited $rc, expected 0"
grep -q "haul-planner: ROS 2 cmd_vel writers (rt/tb3_1/cmd_vel, rt/tb3_2/cmd_vel) QoS: reliable, keep_last 10" \
  "$work/goal.planner.log" || fail "goal: the planner did not print the cmd_vel writers' ROS 2 QoS"
grep -q "haul-planner: ROS 2 pose readers (rt/mocap/payload/pose, rt/mocap/robot1/pose, rt/mocap/robot2/pose) QoS: best_effort" \
  "$work/goal.planner.log" || fail "goal: the planner did not print the pose readers"
for id in 1 2; do
  n=$(twists_of goal $id)
  m=$(moving_of goal $id)
  [[ -n $n && $n -ge 100 ]] || fail "goal: robot $id's base got '$n' twists, expected >= 100"
  [[ -n $m && $m -ge 50 ]] || fail "goal: robot $id's base got '$m' moving twists, expected >= 50"
  # The goal is off the robots' heading: they pivot first, so angular.z must arrive too.
  w=$(robot_line goal $id | sed -n 's/.*max |w| \([0-9.]*\) rad\/s.*/\1/p')
  awk -v w="$w" 'BEGIN { exit !(w != "" && w >= 0.05) }' ||
    fail "goal: robot $id's base got no turning twist (max |w| '$w' rad/s)"
  robot_line goal $id | grep -q "last twist zero" || fail "goal: robot $id's last twist was not zero"
  robot_line goal $id | grep -q "cmd_vel writers matched 1, odom readers matched 1" ||
    fail "goal: robot $id's topics did not match one planner each"
done
grep -q "pose readers matched 3 over 3 topics" "$work/goal.peer.log" ||
  fail "goal: the planner's pose readers did not match the peer's three pose topics"
d=$(sed -n 's/.*final payload .* \([0-9.]*\) m from the goal/\1/p' "$work/goal.peer.log")
awk -v d="$d" 'BEGIN { exit !(d != "" && d <= 0.03) }' || fail "goal: payload ends '$d' m from the goal"

run silence --silence-odom 2 --silence-at-s 2.0
[[ $rc -eq 3 ]] || fail "silence: planner exited $rc, expected 3"
grep -q "haul-planner: exit 3: robot lost: robot 2: no Odometry on rt/tb3_2/odom for 0\.[0-9]* s" \
  "$work/silence.planner.log" || fail "silence: the exit line does not name robot 2's odom topic"
for id in 1 2; do
  robot_line silence $id | grep -q "last twist zero" ||
    fail "silence: robot $id's last twist was not zero"
  zeros=$(robot_line silence $id | sed -n 's/.*after the silence (\([0-9]*\) zero).*/\1/p')
  # goal_hold_s 0.3 s of zero twists at 50 Hz is 15; allow for a loaded host.
  [[ -n $zeros && $zeros -ge 10 ]] ||
    fail "silence: robot $id got '$zeros' zero twists after the loss, expected >= 10"
done

run stuck --stuck 1 --silence-at-s 2.0
[[ $rc -eq 3 ]] || fail "stuck: planner exited $rc, expected 3"
grep -q "haul-planner: exit 3: robot lost: robot 1: its ROS 2 base does not follow rt/tb3_1/cmd_vel" \
  "$work/stuck.planner.log" || fail "stuck: the exit line does not say robot 1 does not follow"
for id in 1 2; do
  robot_line stuck $id | grep -q "last twist zero" || fail "stuck: robot $id's last twist was not zero"
done

run names --idlc-type-names
[[ $rc -eq 3 ]] || fail "names: planner exited $rc, expected 3 (no poses)"
grep -q "no mocap frame received yet (is the ROS 2 mocap driver (rt/mocap/<body>/pose) running?)" \
  "$work/names.planner.log" ||
  fail "names: the planner did not report the missing poses"
for id in 1 2; do
  [[ $(twists_of names $id) == 0 ]] || fail "names: robot $id's base got twists under idlc's type name"
done

echo "ros2_interop_test: PASSED"
