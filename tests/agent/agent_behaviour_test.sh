#!/usr/bin/env bash
# The agent's behaviour over a real bus and real DDS: haul-agent-check starts haul-agent and
# checks start sequence, twist to wheel frames, NaN rejection, watchdog, a silent controller
# and shutdown (see agent_check.cc). Runs on whatever bus it is given:
#   agent_behaviour_test.sh HAUL_AGENT HAUL_AGENT_CHECK PROFILES_XML BUS
#   BUS: socketcan:vcan0 (run it through tests/vcan/run_in_vcan.sh) or unixbus (a bus of its own)
# With socketcan, candump (can-utils) records the bus as an independent witness of the start
# sequence. Bounded: everything stops within 90 s.
set -euo pipefail
agent=$1
check=$2
profiles=$3
bus=$4
here=$(cd "$(dirname "$0")" && pwd)

work=$(mktemp -d)
cleanup() {
  local pids
  pids=$(jobs -p)
  [[ -z "$pids" ]] || kill $pids 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
export HOME=${HOME:-$work}
domain=$((RANDOM % 200 + 1))  # a domain of its own: concurrent runs do not cross-talk
sed -e "s|@DOMAIN@|$domain|" -e "s|@PROFILES@|$profiles|" "$here/team_agent_test.yaml" \
  >"$work/team.yaml"

if [[ "$bus" == unixbus ]]; then
  export HAUL_UNIXBUS_DIR="$work/unixbus"
  bus=unixbus:agent-test
fi

candump_pid=
if [[ "$bus" == socketcan:* ]] && command -v candump >/dev/null; then
  candump -L "${bus#socketcan:}" >"$work/candump.log" 2>&1 &
  candump_pid=$!
fi

# Play systemd's notify socket: the agent must say READY=1, ping WATCHDOG=1 from its loop and
# say STOPPING=1.
python3 - "$work/notify.sock" "$work/notify.log" <<'PY' &
import socket, sys
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(sys.argv[1])
s.settimeout(90)
with open(sys.argv[2], "w", buffering=1) as log:
    while True:
        log.write(s.recv(4096).decode() + "\n")
PY
for _ in $(seq 50); do [[ -S "$work/notify.sock" ]] && break; sleep 0.1; done
export NOTIFY_SOCKET="$work/notify.sock" WATCHDOG_USEC=1000000

status=0
timeout -k 5 80 "$check" "$agent" "$work/team.yaml" 1 "$bus" "$work/agent.log" \
  >"$work/check.log" 2>&1 || status=$?

echo "--- haul-agent"; cat "$work/agent.log" || true
echo "--- haul-agent-check"; cat "$work/check.log"

fail() { echo "agent_behaviour_test ($bus): FAILED: $*"; exit 1; }
[[ $status -eq 0 ]] || fail "haul-agent-check exited with status $status"
grep -q "CAN transport $bus" "$work/agent.log" || fail "the agent did not say which transport it uses"
echo "--- sd_notify: $(sort "$work/notify.log" | uniq -c | tr -s ' \n' ' ')"
grep -q "^READY=1" "$work/notify.log" || fail "no READY=1 on the notify socket"
[[ $(grep -c "^WATCHDOG=1" "$work/notify.log") -ge 3 ]] || fail "fewer than 3 WATCHDOG=1 pings"
grep -q "^STOPPING=1" "$work/notify.log" || fail "no STOPPING=1 on the notify socket"
if [[ -n "$candump_pid" ]]; then
  kill "$candump_pid" 2>/dev/null || true
  wait "$candump_pid" 2>/dev/null || true
  echo "--- candump (first lines)"; head -8 "$work/candump.log"
  # node 1: Set_Controller_Mode(VELOCITY_CONTROL, VEL_RAMP), Set_Axis_State(CLOSED_LOOP_CONTROL)
  grep -q " 02B#0200000002000000$" "$work/candump.log" || fail "candump saw no Set_Controller_Mode to node 1"
  grep -q " 027#0800000000000000$" "$work/candump.log" || fail "candump saw no CLOSED_LOOP_CONTROL to node 1"
fi

# No motor controllers on the bus: the start-up wait is bounded and says why, exit status 1.
# (Last, so the notify socket above saw only the first run.)
unset NOTIFY_SOCKET WATCHDOG_USEC
lonely=$bus
[[ "$bus" == unixbus:* ]] && lonely=unixbus:nobody-here
start_status=0
timeout 20 "$agent" --config "$work/team.yaml" --robot 1 --can "$lonely" >"$work/lonely.log" 2>&1 ||
  start_status=$?
echo "--- haul-agent without controllers (exit $start_status)"; cat "$work/lonely.log"
[[ $start_status -eq 1 ]] || fail "without controllers the agent exited $start_status, not 1"
grep -q "start failed: left motor controller (node 1) did not report closed-loop control within 3.0 s: no heartbeat heard; right motor controller (node 2) did not report" \
  "$work/lonely.log" || fail "the start-up error does not name the silent controllers"
echo "agent_behaviour_test ($bus): PASSED"
