#!/usr/bin/env bash
# Starts haul-agent on a bus of its own, measures it with haul-agent-bench, stops it and prints
# both the bench's figures and the agent's own command-to-CAN latency.
#   run_agent_bench.sh BUILD_DIR [BUS] [SECONDS]
#   BUS: unixbus (default: a userspace bus of its own) or socketcan:vcan0 (run this script
#        through tests/vcan/run_in_vcan.sh)
# Runs in a private network namespace when it may, on a DDS domain of its own.
set -euo pipefail
build=$1
bus=${2:-unixbus}
seconds=${3:-10}
root=$(cd "$(dirname "$0")/../.." && pwd)

if [[ "${HAUL_IN_NETNS:-}" != 1 ]] && [[ "$bus" == unixbus ]] && unshare -n true 2>/dev/null; then
  export HAUL_IN_NETNS=1
  exec unshare -n bash "$0" "$@"
fi
[[ "${HAUL_IN_NETNS:-}" == 1 ]] && ip link set lo up

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
export HOME=${HOME:-$work}
sed -e "s|@DOMAIN@|$((RANDOM % 200 + 1))|" -e "s|@PROFILES@|$root/deploy/dds/haul_profiles.xml|" \
  "$root/tests/agent/team_agent_test.yaml" >"$work/team.yaml"
if [[ "$bus" == unixbus ]]; then
  export HAUL_UNIXBUS_DIR="$work/unixbus"
  bus=unixbus:bench
fi

"$build/robot_agent/haul-agent" --config "$work/team.yaml" --robot 1 --can "$bus" \
  >"$work/agent.log" 2>&1 &
agent=$!
status=0
timeout 120 "$build/robot_agent/haul-agent-bench" --config "$work/team.yaml" --robot 1 \
  --can "$bus" --agent-pid "$agent" --seconds "$seconds" || status=$?
kill -TERM "$agent"
wait "$agent" || true
grep "command-to-CAN latency\|CAN transport" "$work/agent.log" | sed 's/^/  /'
exit $status
