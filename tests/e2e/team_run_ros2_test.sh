#!/usr/bin/env bash
# End-to-end with a mixed team: haul-launch runs the Experiment 3 team with robots 1 and 2 on
# haul-agent and robots 3 and 4 on the ROS 2 cmd_vel path (their base drivers played by
# haul-ros2-base on Cyclone DDS), on the userspace CAN bus, while haul-monitor watches in a
# detached tmux session. The report must show the goal within 2 cm, no collision, inter-robot
# error under 2 cm, no crash; the monitor, captured mid-run, must show the running plan, the
# payload, the mocap rate and all four robots (haul ones active, ROS 2 ones alive) with their
# commands and wheel speeds; q must quit it.
#   team_run_ros2_test.sh LAUNCH MONITOR TEAM SCENARIO
# Runs inside a private network namespace when it may, so no traffic leaves the machine.
set -euo pipefail
launch=$1 monitor=$2 team=$3 scenario=$4
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../lib/monitor_tmux.sh"
if [[ "${HAUL_IN_NETNS:-}" != 1 ]] && unshare -n true 2>/dev/null; then
  HAUL_IN_NETNS=1 exec unshare -n bash "$0" "$@"
fi
if [[ "${HAUL_IN_NETNS:-}" == 1 ]]; then
  ip link set lo up
  # Cyclone DDS (haul-ros2-base) discovers over multicast, as on a robot LAN; without the flag
  # on the namespace's loopback it finds the planner only seconds later.
  ip link set lo multicast on
fi
out=$(mktemp -d /tmp/haul-e2e-ros2.XXXXXX)
trap 'monitor_stop; echo "team_run_ros2_test: report and logs kept in $out"' EXIT
fail() { echo "team_run_ros2_test: FAILED: $*"; exit 1; }

monitor_start "$out" "$monitor" --config "$team"
"$launch" --config "$team" --scenario "$scenario" --out "$out" --bus "unixbus:e2e-ros2-$$" \
  --timeout-s 120 >"$out/stdout.txt" 2>"$out/stderr.txt" &
launch_pid=$!
# Two screens while the team drives: once the planner is a few steps in.
for _ in $(seq 600); do
  grep -q "planner: step [3-9]/" "$out/stderr.txt" 2>/dev/null && break
  kill -0 "$launch_pid" 2>/dev/null || break
  sleep 0.2
done
monitor_capture >"$out/monitor1.txt"
sleep 2
monitor_capture >"$out/monitor2.txt"
wait "$launch_pid" || true
cat "$out/stderr.txt" "$out/stdout.txt"
monitor_quit || fail "q did not end haul-monitor with exit 0"

[[ -s $out/stdout.txt ]] || fail "haul-launch printed nothing"
last=$(tail -n 1 "$out/stdout.txt")
[[ $last == "report: $out" ]] || fail "last line is '$last'"
for p in haul-agent-1 haul-agent-2 haul-ros2-base-3 haul-ros2-base-4; do
  grep -q "process $p: exit 0" "$out/stdout.txt" || fail "$p did not run and stop cleanly"
done
grep -q "haul-planner: ROS 2 cmd_vel writers (rt/tb3_3/cmd_vel, rt/tb3_4/cmd_vel)" \
  "$out/logs/haul-planner.log" || fail "the planner did not stream to the ROS 2 robots"
for id in 3 4; do
  used=$(sed -n 's/.*cmd_vel: \([0-9]*\) used.*/\1/p' "$out/logs/haul-ros2-base-$id.log")
  [[ -n $used && $used -ge 500 ]] || fail "robot $id's base used '$used' twists, expected >= 500"
done
bash "$here/check_report.sh" "$out" 0.02 0.02

echo "--- haul-monitor mid-run:"
sed '/^$/d' "$out/monitor2.txt"
for n in 1 2; do
  s=$out/monitor$n.txt
  grep -q "^haul-monitor: team exp3-mixed, 4 robots" "$s" || fail "monitor $n: no title"
  grep -Eq "^PLAN     running  step [0-9]+/12  to goal [0-9.]+ m  solve [0-9.]+ ms" "$s" ||
    fail "monitor $n: no running plan with its solve time"
  grep -Eq "^PAYLOAD  x [+-][0-9.]+ m  y [+-][0-9.]+ m" "$s" || fail "monitor $n: no payload pose"
  grep -Eq "^MOCAP    bridge haul/mocap_frame: [0-9]+ Hz" "$s" || fail "monitor $n: no mocap rate"
  for id in 1 2; do
    grep -Eq "^ +$id haul  active +[-a-z_,]+ +0\.[0-9]{3} s +(drive|pivot|stop) .* [+-][0-9.]+ / +[+-][0-9.]+ " "$s" ||
      fail "monitor $n: no active haul row for robot $id"
  done
  for id in 3 4; do
    grep -Eq "^ +$id ros2  alive +- +0\.[0-9]{3} s +(drive|stop) .* [+-][0-9.]+ / +[+-][0-9.]+ " "$s" ||
      fail "monitor $n: no alive ROS 2 row for robot $id"
  done
done
[[ $(grep "^PAYLOAD" "$out/monitor1.txt") != $(grep "^PAYLOAD" "$out/monitor2.txt") ]] ||
  fail "the monitor's payload pose did not change in 2 s"
if pgrep -f -- "--out $out" >/dev/null || pgrep -f -- "e2e-ros2-$$" >/dev/null; then
  fail "processes of the run are still running"
fi
monitor_stop
trap - EXIT
rm -rf "$out"
echo "team_run_ros2_test: PASSED"
