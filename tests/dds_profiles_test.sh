#!/usr/bin/env bash
# The participant profiles of deploy/dds/haul_profiles.xml, across processes:
#   - haul_participant_loopback: a planner and an agent of haul-dds-smoke exchange commands and
#     statuses over 127.0.0.1 only;
#   - haul_participant_discovery_client: with no Discovery Server, the same two never meet; with
#     `fastdds discovery` (Debian's fastdds-tools) on 127.0.0.1:11811, they do;
#   - haul_participant's lease: a writer's process killed with SIGKILL is dropped by its reader
#     within the 3 s participant lease (Fast DDS's default would take 20 s).
# Inside a private network namespace when it may; stops by itself within about 40 s.
#   usage: dds_profiles_test.sh HAUL_DDS_SMOKE HAUL_SECURITY_PROBE PROFILES_XML TEAM_TEMPLATE
set -euo pipefail
smoke=$1 probe=$2 profiles=$3 template=$4

source "$(dirname "$0")/lib/private_netns.sh"
haul_private_netns dds_profiles_test "$@"

work=$(mktemp -d)
server=
# `fastdds discovery` is a wrapper that starts fast-discovery-server: the server runs in its own
# process group so that killing the group stops both, on every way out.
stop_server() { [ -z "$server" ] || kill -- -"$server" 2>/dev/null || true; server=; }
trap 'stop_server; kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
domain=$((RANDOM % 200 + 1))
fail() { echo "dds_profiles_test: FAILED: $*"; exit 1; }

# exchange PROFILE TIMEOUT_S: a planner and robot 1's agent; the planner's exit status.
exchange() {
  timeout 30 "$smoke" --role agent --robot-id 1 --count 3 --profiles "$profiles" \
    --domain "$domain" --participant-profile "$1" --timeout-s "$2" >"$work/agent.log" 2>&1 &
  local agent=$! status=0
  timeout 30 "$smoke" --role planner --robots 1 --count 3 --profiles "$profiles" \
    --domain "$domain" --participant-profile "$1" --timeout-s "$2" >"$work/planner.log" 2>&1 ||
    status=$?
  wait "$agent" || true
  echo "--- $1 (planner exit $status)"
  tail -n 2 "$work/planner.log"
  return "$status"
}

exchange haul_participant_loopback 15 || fail "no exchange with the loopback profile"

! exchange haul_participant_discovery_client 4 ||
  fail "the discovery-client profile discovered peers without a Discovery Server"
setsid fastdds discovery -i 0 -l 127.0.0.1 -p 11811 >"$work/server.log" 2>&1 &
server=$!
exchange haul_participant_discovery_client 15 ||
  { cat "$work/server.log"; fail "no exchange through the Discovery Server"; }
stop_server

# The participant lease of the default profile.
sed -e "s|@DOMAIN@|$domain|" -e "s|@PROFILES@|$profiles|" "$template" >"$work/team.yaml"
"$probe" listen --config "$work/team.yaml" --role monitor --topic mocap --seconds 8 \
  >"$work/listen.log" 2>&1 &
listener=$!
"$probe" send --config "$work/team.yaml" --role bridge --topic mocap --seconds 30 \
  >"$work/send.log" 2>&1 &
sender=$!
for _ in $(seq 100); do grep -q "matched writers 1" "$work/listen.log" && break; sleep 0.1; done
grep -q "matched writers 1" "$work/listen.log" || fail "the listener never matched the writer"
killed_ns=$(date +%s%N)
kill -9 "$sender"
wait "$listener" || true
echo "--- lease"; cat "$work/listen.log"
dropped_ns=$(awk '/matched writers 0 at/ {print $6; exit}' "$work/listen.log")
[[ -n $dropped_ns ]] || fail "the killed writer was not dropped within 7 s"
dropped_ms=$(((dropped_ns - killed_ns) / 1000000))
echo "killed writer dropped after $dropped_ms ms (participant lease 3 s)"
[[ $dropped_ms -le 4500 ]] || fail "the killed writer was dropped after $dropped_ms ms, not within the 3 s lease"
echo "dds_profiles_test: PASSED"
