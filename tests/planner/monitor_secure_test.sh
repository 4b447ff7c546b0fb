#!/usr/bin/env bash
# haul-monitor with DDS Security on: a secured team (haul-security's folder; robot 1's real
# haul-agent on two simulated ODrive axes, the planner waiting for the team) and haul-monitor in
# tmux as the read-only monitor role. It must say that security is on and as whom, and show the
# planner's state and robot 1's agent (its status topic is readable by the monitor role; its
# command topic is not, and no reader for it is made). The same monitor without the team's
# security files must see nothing of the team, and q must quit it. Inside a private network
# namespace when it may; about 15 s.
#   usage: monitor_secure_test.sh HAUL_PLANNER HAUL_AGENT HAUL_ODRIVE_PEER HAUL_MONITOR
#                                 HAUL_SECURITY PROFILES
set -euo pipefail
planner=$1 agent=$2 peer=$3 monitor=$4 security=$5
profiles=$(realpath "$6")
here=$(cd "$(dirname "$0")" && pwd)

source "$here/../lib/private_netns.sh"
source "$here/../lib/monitor_tmux.sh"
haul_private_netns monitor_secure_test "$@"

work=$(mktemp -d)
trap 'monitor_stop; kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
export HOME=${HOME:-$work} HAUL_UNIXBUS_DIR=$work/unixbus
domain=$((RANDOM % 200 + 1))
fail() {
  for f in "$work"/*.log "$work"/screen*.txt; do [[ -f $f ]] && { echo "--- $f"; tail -n 20 "$f"; }; done
  echo "monitor_secure_test: FAILED: $*"
  exit 1
}

bash "$security" team "$work/sec" --domain "$domain" --robots 1 --team mon >/dev/null
team_yaml() {  # team_yaml SECURITY_ENABLED
  cat <<YAML
team_name: mon
payload: {mocap_body: payload}
dds: {domain_id: $domain, profiles_file: $profiles, participant_profile: haul_participant_loopback,
      security: {enabled: $1, dir: $work/sec}}
robots:
  - {id: 1, mocap_body: robot1, formation: {x_m: 0.5, y_m: 0.0},
     can: {interface: unixbus:mon, left_node_id: 1, right_node_id: 2}}
planner: {goal: [1.0, 0.0, 0.0], start_timeout_s: 60}
YAML
}
team_yaml true >"$work/team.yaml"
team_yaml false >"$work/outsider.yaml"

"$peer" --bus unixbus:mon --nodes 1,2 --seconds 60 >"$work/peer.log" 2>&1 &
for _ in $(seq 50); do grep -q "^peer: 2 axes" "$work/peer.log" && break; sleep 0.1; done
"$agent" --config "$work/team.yaml" --robot 1 >"$work/agent.log" 2>&1 &
"$planner" --config "$work/team.yaml" --max-duration-s 50 >"$work/planner.log" 2>&1 &
monitor_start "$work" "$monitor" --config "$work/team.yaml"
for _ in $(seq 100); do grep -q "closed-loop control after" "$work/agent.log" && break; sleep 0.1; done
grep -q "closed-loop control after" "$work/agent.log" || fail "the secure agent did not start"
# The planner prints its security line once its participant exists (a secured one takes longer
# to make than the agent takes to arm its axes on a loaded host).
for _ in $(seq 100); do grep -q "DDS Security on" "$work/planner.log" && break; sleep 0.1; done
grep -q "DDS Security on" "$work/planner.log" || fail "the planner did not run secured"

# Until the monitor shows the planner and the agent (bounded).
for _ in $(seq 60); do
  monitor_capture >"$work/screen.txt"
  grep -q "^PLAN     wait_for_team" "$work/screen.txt" &&
    grep -Eq "^ +1 haul  (idle|active) " "$work/screen.txt" && break
  sleep 0.25
done
s=$work/screen.txt
grep -q "^haul-monitor: team mon, 1 robots, DDS domain $domain" "$s" || fail "no title"
grep -q "^DDS Security on, as monitor" "$s" || fail "the monitor does not say it runs secured as monitor"
grep -q "^PLAN     wait_for_team" "$s" || fail "the secured monitor does not see the planner"
grep -Eq "^ +1 haul  (idle|active) +- +" "$s" || fail "the secured monitor does not see robot 1's agent"
sed '/^$/d' "$s"
monitor_quit || fail "q did not end haul-monitor with exit 0"

# Without the team's certificate nothing of the team is visible.
timeout 20 "$monitor" --config "$work/outsider.yaml" --once --plain >"$work/outsider.txt" 2>&1 ||
  fail "the outsider's monitor failed: $(cat "$work/outsider.txt")"
grep -q "^DDS Security off" "$work/outsider.txt" || fail "the outsider's monitor does not say security is off"
grep -q "^PLAN     no PlanStatus yet" "$work/outsider.txt" || fail "an outsider saw the planner"
grep -Eq "^ +1 haul  unheard " "$work/outsider.txt" || fail "an outsider saw robot 1's agent"
echo "monitor_secure_test: PASSED"
