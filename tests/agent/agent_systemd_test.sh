#!/usr/bin/env bash
# What deploy/systemd/haul-agent@.service relies on, against a real haul-agent on a userspace
# CAN bus with two simulated ODrive axes (haul-odrive-peer):
#   watchdog           under a fake NOTIFY_SOCKET (fake_notify_socket.py): READY=1 once the
#                      axes are up; WATCHDOG=1 at the rate the agent picks from WATCHDOG_USEC
#                      (the unit's WatchdogSec=1, then 0.4 s); no ping while the process is
#                      stopped (SIGSTOP: a stuck loop), pings again after SIGCONT; STOPPING=1.
#   stop-after-crash   the agent is killed (SIGKILL) while the wheels turn; the controllers keep
#                      their last setpoint; `haul-agent --stop-motors` (the unit's
#                      ExecStopPost=) then sends zero speed and idle to both.
#   realtime           agent.realtime_priority 20 and agent.lock_memory: as root, the control
#                      loop and CAN reader threads (two, and only those) run SCHED_FIFO 20 and
#                      the memory is locked; without CAP_SYS_NICE, CAP_IPC_LOCK and with
#                      RLIMIT_RTPRIO 0 (a unit without LimitRTPRIO=), the agent warns, naming
#                      the key and the unit setting, and runs its axes as without.
#   usage: agent_systemd_test.sh MODE HAUL_AGENT HAUL_ODRIVE_PEER HAUL_SECURITY_PROBE PROFILES
# Inside a private network namespace when it may; each mode stops by itself within 40 s.
set -euo pipefail
mode=$1 agent=$2 peer=$3 probe=$4 profiles=$5
here=$(cd "$(dirname "$0")" && pwd)

source "$here/../lib/private_netns.sh"
haul_private_netns "agent_systemd_test ($mode)" "$@"

work=$(mktemp -d)
cleanup() {
  local pids
  pids=$(jobs -p)
  [[ -z "$pids" ]] || kill -CONT $pids 2>/dev/null || true
  [[ -z "$pids" ]] || kill $pids 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
export HOME=${HOME:-$work} HAUL_UNIXBUS_DIR=$work/unixbus
domain=$((RANDOM % 200 + 1))
sed -e "s|@DOMAIN@|$domain|" -e "s|@PROFILES@|$profiles|" "$here/team_agent_test.yaml" \
  >"$work/team.yaml"
fail() {
  echo "--- haul-agent"; cat "$work/agent.log" 2>/dev/null || true
  echo "agent_systemd_test ($mode): FAILED: $*"
  exit 1
}
now_ns() { date +%s%N; }

# start_peer NAME: two fresh ODrive axes on unixbus:NAME (a run that ends in a fault leaves
# its axes estopped, as real ones would be); sets $bus and $peer_pid.
start_peer() {
  bus=unixbus:$1
  "$peer" --bus "$bus" --nodes 1,2 --seconds 60 >"$work/peer.log" 2>&1 &
  peer_pid=$!
  for _ in $(seq 50); do grep -q "^peer: 2 axes" "$work/peer.log" && break; sleep 0.1; done
}

# start_agent LOG [ENV...]: the agent of robot 1 on the peer's bus; sets $agent_pid.
start_agent() {
  local log=$1
  shift
  env "$@" "$agent" --config "$work/team.yaml" --robot 1 --can "$bus" >"$log" 2>&1 &
  agent_pid=$!
}

# run_watchdog WATCHDOG_USEC STOP(yes|no): one agent under a fake notify socket.
run_watchdog() {
  local usec=$1 stop=$2 sock=$work/notify-$1.sock log=$work/notify-$1.log
  python3 "$here/fake_notify_socket.py" listen "$sock" "$log" 30 &
  local listener=$!
  for _ in $(seq 50); do [[ -S $sock ]] && break; sleep 0.1; done
  start_peer "axes-$usec"
  start_agent "$work/agent.log" NOTIFY_SOCKET="$sock" WATCHDOG_USEC="$usec"
  for _ in $(seq 100); do grep -q "READY=1" "$log" 2>/dev/null && break; sleep 0.1; done
  grep -q "READY=1" "$log" || fail "no READY=1 within 10 s (WATCHDOG_USEC $usec)"
  sleep 2.5
  local args=()
  if [[ $stop == yes ]]; then
    local stopped continued
    stopped=$(now_ns)
    kill -STOP "$agent_pid"
    sleep 2.5  # over WatchdogSec: systemd would have killed it
    continued=$(now_ns)
    kill -CONT "$agent_pid"
    sleep 1.5
    args=("$stopped" "$continued")
  fi
  kill -TERM "$agent_pid"
  wait "$agent_pid" || fail "the agent did not exit 0 on SIGTERM"
  sleep 0.2
  kill "$peer_pid" "$listener" 2>/dev/null || true
  wait "$peer_pid" 2>/dev/null || true
  wait "$listener" 2>/dev/null || true
  echo "--- WATCHDOG_USEC=$usec"
  python3 "$here/fake_notify_socket.py" check "$log" "$usec" "${args[@]}" ||
    fail "the notifications do not follow WATCHDOG_USEC $usec"
  grep -q " STOPPING=1$" "$log" || fail "no STOPPING=1 on SIGTERM"
}

case $mode in
  watchdog)
    run_watchdog 1000000 yes  # the unit's WatchdogSec=1
    run_watchdog 400000 no    # another WatchdogSec: the ping interval follows it
    ;;
  stop-after-crash)
    start_peer axes
    start_agent "$work/agent.log"
    for _ in $(seq 100); do grep -q "closed-loop control after" "$work/agent.log" && break; sleep 0.1; done
    "$probe" send --config "$work/team.yaml" --role planner --topic command:1 --seconds 30 \
      >"$work/planner.log" 2>&1 &
    planner=$!
    turning() { awk '$1 == "vel" && ($5 + 0 > 0.01 || $5 + 0 < -0.01)' "$work/peer.log" | wc -l; }
    for _ in $(seq 100); do [[ $(turning) -gt 10 ]] && break; sleep 0.1; done
    [[ $(turning) -gt 10 ]] || fail "the wheels never turned under the planner's commands"
    kill -9 "$agent_pid"  # a crash: no shutdown frames
    wait "$agent_pid" 2>/dev/null || true
    crashed=$(now_ns)
    kill "$planner"
    sleep 0.3
    # After the crash nothing stopped the controllers: the last setpoint is still moving.
    last_vel=$(awk '$1 == "vel" && $4 == 1 {v = $5} END {print v}' "$work/peer.log")
    awk -v t="$crashed" '$2 > t' "$work/peer.log" | grep -q . &&
      fail "frames reached the controllers after the crash"
    echo "after SIGKILL: node 1's last setpoint is $last_vel rev/s"
    [[ $(awk -v v="$last_vel" 'BEGIN {print (v + 0 > 0.01)}') == 1 ]] ||
      fail "node 1 was not left turning by the crash (last setpoint $last_vel)"
    stop_status=0
    "$agent" --config "$work/team.yaml" --robot 1 --can "$bus" --stop-motors \
      >"$work/stop.log" 2>&1 || stop_status=$?
    sleep 0.3
    cat "$work/stop.log"
    [[ $stop_status -eq 0 ]] || fail "--stop-motors exited $stop_status"
    echo "--- frames after the crash"; awk -v t="$crashed" '$2 > t' "$work/peer.log" | head -8
    for node in 1 2; do
      awk -v t="$crashed" -v n="$node" '$2 > t && $1 == "vel" && $4 == n && $5 + 0 == 0' \
        "$work/peer.log" | grep -q . || fail "no zero speed to node $node after the crash"
      awk -v t="$crashed" -v n="$node" '$2 > t && $1 == "state" && $4 == n && $5 == 1' \
        "$work/peer.log" | grep -q . || fail "no Set_Axis_State IDLE to node $node"
    done
    ;;
  realtime)
    sed -i 's|start_timeout_s: 3.0}|start_timeout_s: 3.0, realtime_priority: 20, lock_memory: true}|' \
      "$work/team.yaml"
    grep -q "realtime_priority: 20" "$work/team.yaml" || fail "could not set the switches"
    up() { for _ in $(seq 100); do grep -q "closed-loop control after" "$1" && return 0; sleep 0.1; done; return 1; }
    # FIFO threads of the agent: field 41 of /proc/PID/task/TID/stat is the policy (1: FIFO).
    fifo_threads() { awk '{sub(/.*\) /, ""); if ($39 == 1) n++} END {print n + 0}' /proc/"$1"/task/*/stat; }
    start_peer rt-allowed
    start_agent "$work/agent.log"
    up "$work/agent.log" || fail "the axes did not come up with the switches on"
    cat "$work/agent.log"
    grep -q "agent.realtime_priority: control loop thread at SCHED_FIFO priority 20" "$work/agent.log" ||
      fail "the control loop did not say it runs at SCHED_FIFO 20"
    grep -q "agent.realtime_priority: CAN reader thread at SCHED_FIFO priority 20" "$work/agent.log" ||
      fail "the CAN reader did not say it runs at SCHED_FIFO 20"
    grep -q "agent.lock_memory: memory locked" "$work/agent.log" || fail "memory was not locked"
    n=$(fifo_threads "$agent_pid")
    echo "SCHED_FIFO threads: $n of $(ls /proc/$agent_pid/task | wc -l)"
    [[ $n == 2 ]] || fail "expected the 2 agent threads at SCHED_FIFO, not $n (Fast DDS's stay normal)"
    grep -E "^VmLck:" /proc/"$agent_pid"/status
    [[ $(awk '/^VmLck:/ {print $2}' /proc/"$agent_pid"/status) -gt 0 ]] || fail "VmLck is 0"
    kill -TERM "$agent_pid"; wait "$agent_pid" || fail "the agent did not exit 0 on SIGTERM"
    kill "$peer_pid" 2>/dev/null || true; wait "$peer_pid" 2>/dev/null || true
    # Not allowed: no capabilities for it, RLIMIT_RTPRIO 0, RLIMIT_MEMLOCK 64 KiB.
    start_peer rt-refused
    env -- setpriv --bounding-set=-sys_nice,-ipc_lock --inh-caps=-sys_nice,-ipc_lock -- \
      prlimit --rtprio=0 --memlock=65536 -- \
      "$agent" --config "$work/team.yaml" --robot 1 --can "$bus" >"$work/agent.log" 2>&1 &
    agent_pid=$!
    up "$work/agent.log" || fail "without the rights the agent did not bring its axes up"
    cat "$work/agent.log"
    grep -q "warning: agent.realtime_priority: control loop thread: SCHED_FIFO priority 20 refused (Operation not permitted; RLIMIT_RTPRIO is 0): allow it with LimitRTPRIO=20" \
      "$work/agent.log" || fail "no warning naming agent.realtime_priority and LimitRTPRIO="
    grep -q "warning: agent.lock_memory: memory not locked: RLIMIT_MEMLOCK is 65536 bytes" \
      "$work/agent.log" || fail "no warning naming agent.lock_memory and its limit"
    [[ $(fifo_threads "$agent_pid") == 0 ]] || fail "a thread runs at SCHED_FIFO without the rights"
    kill -TERM "$agent_pid"; wait "$agent_pid" || fail "the agent did not exit 0 on SIGTERM"
    ;;
  *) echo "usage: agent_systemd_test.sh watchdog|stop-after-crash|realtime ..." >&2; exit 2 ;;
esac
echo "agent_systemd_test ($mode): PASSED"
