#!/usr/bin/env bash
# Cross-process DDS test: one planner-side and two agent-side processes of haul-dds-smoke
# exchange RobotCommand and RobotStatus over Fast DDS with haul's XML profiles, and this script
# asserts what arrived. It stops by itself within 30 s. When it may (root or user namespaces),
# it runs inside a private network namespace with only loopback up, so no traffic leaves the
# machine.
#   usage: dds_exchange_test.sh HAUL_DDS_SMOKE PROFILES_XML
set -euo pipefail
smoke=$1
profiles=$2

source "$(dirname "$0")/lib/private_netns.sh"
haul_private_netns dds_exchange_test "$@"

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
domain=$((RANDOM % 200 + 1))  # a domain of its own: concurrent runs do not cross-talk

timeout 30 "$smoke" --role agent --robot-id 1 --count 5 --profiles "$profiles" --domain "$domain" \
  >"$work/agent1.log" 2>&1 &
a1=$!
timeout 30 "$smoke" --role agent --robot-id 2 --count 5 --profiles "$profiles" --domain "$domain" \
  >"$work/agent2.log" 2>&1 &
a2=$!
status=0
timeout 30 "$smoke" --role planner --robots 1,2 --count 5 --profiles "$profiles" \
  --domain "$domain" >"$work/planner.log" 2>&1 || status=$?
wait "$a1" || status=$?
wait "$a2" || status=$?

for f in planner agent1 agent2; do echo "--- $f"; cat "$work/$f.log"; done

fail() { echo "dds_exchange_test: FAILED: $*"; exit 1; }
[[ $status -eq 0 ]] || fail "a process exited with status $status"
grep -q "planner: command writer QoS: best_effort, keep_last 1, deadline 0.1 s, liveliness manual_by_topic lease 0.5 s" \
  "$work/planner.log" || fail "the XML profile was not applied to the command writer"
for id in 1 2; do
  grep -q "planner: received status robot $id state active last_command_sequence 5" \
    "$work/planner.log" || fail "planner did not receive robot $id's status echoing sequence 5"
  # Best effort: an early command may be lost while discovery settles, but the last one is
  # re-sent until echoed, so it must arrive, with this robot's own twist.
  grep -q "agent $id: received command sequence 5 mode drive linear 0.$id" \
    "$work/agent$id.log" || fail "agent $id did not receive command 5"
  # Each agent sees only its own commands.
  other=$((3 - id))
  ! grep -q "linear 0.$other" "$work/agent$id.log" || fail "agent $id acted on robot $other's command"
done
echo "dds_exchange_test: PASSED"
