#!/usr/bin/env bash
# DDS Security across processes: only the team's planner drives a robot, only the bridge
# publishes mocap, and bad security files stop a process with an error naming the file.
#
# A real haul-agent for robot 1 (security on, role agent-1) drives two simulated ODrive axes
# (haul-odrive-peer) on a userspace CAN bus; a mocap reader with the planner's identity listens.
# Then, one after the other, each for a few seconds, they try to drive robot 1 and to publish a
# forged mocap frame (haul-security-probe, frame numbers told apart by block):
#   no-cert   a participant without DDS Security
#   agent-3   robot 3's own certificate and permissions: its writers are refused at once
#   rogue-ca  robot 3's certificate with permissions for every topic, signed by another CA
#   self-sign robot 3's certificate with such permissions signed by robot 3's own key, and the
#             identity CA as its permissions CA: what a single-CA setup would accept
#             (CVE-2023-24010); the probe skips haul's own checks, as an attacker would
#   planner   the team's planner and bridge: the control, which must move the wheels and whose
#             frames must arrive, so that silence in the other phases means something
# The wheels must not turn before the control, and no forged frame may arrive. Then tampered
# governance, permissions signed by another CA and an expired certificate each stop haul-agent
# (exit 1) with an error naming the file and the reason, and Fast DDS alone refuses them too.
# Inside a private network namespace when it may; about 30 s.
#   usage: security_test.sh HAUL_AGENT HAUL_ODRIVE_PEER HAUL_SECURITY_PROBE HAUL_SECURITY PROFILES
set -euo pipefail
agent=$1 peer=$2 probe=$3 security=$4 profiles=$5
here=$(cd "$(dirname "$0")" && pwd)

source "$here/../lib/private_netns.sh"
haul_private_netns security_test "$@"

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
export HOME=${HOME:-$work} HAUL_UNIXBUS_DIR=$work/unixbus
domain=$((RANDOM % 200 + 1))
fail() {
  for f in agent peer listen; do echo "--- $f"; tail -n 20 "$work/$f.log" 2>/dev/null || true; done
  echo "security_test: FAILED: $*"
  exit 1
}
now_ns() { date +%s%N; }

# The team's folder, and a team file that switches security on.
bash "$security" team "$work/sec" --domain "$domain" --robots 1,3 --team sec-test >/dev/null
team_file() {  # team_file SECURITY_DIR OUT
  sed -e "s|@DOMAIN@|$domain|" -e "s|@PROFILES@|$profiles|" \
      -e "s|^dds: {\(.*\)}$|dds: {\1, participant_profile: haul_participant_loopback, security: {enabled: true, dir: $1}}|" \
      "$here/../agent/team_agent_test.yaml" >"$2"
}
team_file "$work/sec" "$work/team.yaml"
grep -q "security: {enabled: true" "$work/team.yaml" || fail "could not make the secure team file"

# The attackers' folders (what someone holding robot 3's key could make).
S=$work/sec
forge() {  # robot 3's permissions opened to every topic
  sed -e 's|<topic>haul/robot/3/status</topic>|<topic>*</topic>|' \
      -e 's|<topic>haul/robot/3/command</topic>|<topic>*</topic>|' "$S/agent-3/permissions.xml"
}
smime_sign() { openssl smime -sign -text -in "$1" -out "$2" -signer "$3" -inkey "$4"; }
bash "$security" init "$work/rogue-ca-keys" >/dev/null
for d in rogue self; do
  mkdir -p "$work/$d/agent-3"
  cp "$S/identity_ca.cert.pem" "$work/$d/"
  cp "$S/agent-3/cert.pem" "$S/agent-3/key.pem" "$work/$d/agent-3/"
  forge >"$work/$d/agent-3/permissions.xml"
done
R=$work/rogue-ca-keys
cp "$R/permissions_ca.cert.pem" "$work/rogue/"
smime_sign "$S/governance.xml" "$work/rogue/governance.p7s" "$R/permissions_ca.cert.pem" "$R/ca/permissions_ca.key.pem"
smime_sign "$work/rogue/agent-3/permissions.xml" "$work/rogue/agent-3/permissions.p7s" \
  "$R/permissions_ca.cert.pem" "$R/ca/permissions_ca.key.pem"
cp "$S/identity_ca.cert.pem" "$work/self/permissions_ca.cert.pem"
smime_sign "$S/governance.xml" "$work/self/governance.p7s" "$S/agent-3/cert.pem" "$S/agent-3/key.pem"
smime_sign "$work/self/agent-3/permissions.xml" "$work/self/agent-3/permissions.p7s" \
  "$S/agent-3/cert.pem" "$S/agent-3/key.pem"

# Robot 1: the axes, its agent, and a mocap reader as the planner.
"$peer" --bus unixbus:sec --nodes 1,2 --seconds 120 >"$work/peer.log" 2>&1 &
for _ in $(seq 50); do grep -q "^peer: 2 axes" "$work/peer.log" && break; sleep 0.1; done
"$agent" --config "$work/team.yaml" --robot 1 --can unixbus:sec >"$work/agent.log" 2>&1 &
agent_pid=$!
"$probe" listen --config "$work/team.yaml" --role planner --topic mocap --seconds 60 \
  >"$work/listen.log" 2>&1 &
listener=$!
for _ in $(seq 100); do grep -q "closed-loop control after" "$work/agent.log" && break; sleep 0.1; done
grep -q "closed-loop control after" "$work/agent.log" || fail "the secure agent did not start"

# attack NAME BLOCK EXPECTED_EXIT PROBE_ARGS...: drive robot 1 and forge mocap at once.
attack() {
  local name=$1 block=$2 want=$3
  shift 3
  local c=0 m=0
  "$probe" send --config "$work/team.yaml" --topic command:1 --seconds 2.5 "$@" \
    >"$work/$name-command.log" 2>&1 &
  local cp=$!
  "$probe" send --config "$work/team.yaml" --topic mocap --seconds 2.5 \
    --frame-base $((block * 1000000)) "$@" >"$work/$name-mocap.log" 2>&1 || m=$?
  wait "$cp" || c=$?
  echo "--- $name: command exit $c, mocap exit $m"
  grep -h "^probe:" "$work/$name-command.log" "$work/$name-mocap.log"
  [[ $c -eq $want && $m -eq $want ]] ||
    fail "$name: the probes exited $c (command) and $m (mocap), not $want"
}
attack no-cert 1 0 --role planner --no-security
attack agent-3 2 3 --role agent-3
grep -q "role 'agent-3' may not publish 'haul/robot/1/command'" "$work/agent-3-command.log" ||
  fail "robot 3's refused command writer was not explained"
grep -q "role 'agent-3' may not publish 'haul/mocap_frame'" "$work/agent-3-mocap.log" ||
  fail "robot 3's refused mocap writer was not explained"
attack rogue-ca 3 0 --role agent-3 --security-dir "$work/rogue"
attack self-sign 4 0 --role agent-3 --security-dir "$work/self" --no-file-checks
control_ns=$(now_ns)
"$probe" send --config "$work/team.yaml" --topic command:1 --seconds 3 --role planner \
  >"$work/control-command.log" 2>&1 &
control=$!
"$probe" send --config "$work/team.yaml" --topic mocap --seconds 3 --role bridge \
  --frame-base 9000000 >"$work/control-mocap.log" 2>&1
wait "$control"
echo "--- planner and bridge (control)"; grep -h "^probe:" "$work"/control-*.log
kill "$listener"
wait "$listener" || true
echo "--- mocap reader (planner)"; grep "received" "$work/listen.log"

turning() {  # Set_Input_Vel frames with a non-zero speed, after/before a time
  awk -v t="$2" -v after="$1" '$1 == "vel" && ($5 + 0 > 0.01 || $5 + 0 < -0.01) &&
    ((after == "after" && $2 >= t) || (after == "before" && $2 < t))' "$work/peer.log" | wc -l
}
before=$(turning before "$control_ns")
after=$(turning after "$control_ns")
echo "non-zero wheel speeds: $before before the planner's turn, $after after"
[[ $before -eq 0 ]] || fail "a participant other than the planner moved robot 1's wheels"
[[ $after -gt 10 ]] || fail "the planner could not move the wheels: the check would mean nothing"
for block in 1 2 3 4; do
  ! grep -q "received block $block:" "$work/listen.log" ||
    fail "a forged mocap frame (block $block) reached the planner's reader"
done
grep -qE "received block 9: ([2-9][0-9]|[1-9][0-9]{2,})$" "$work/listen.log" ||
  fail "the bridge's frames did not reach the planner's reader"
kill "$agent_pid"
wait "$agent_pid" || true

# Bad files: each one stops haul-agent with the file and the reason; Fast DDS alone (the probe
# without haul's checks) refuses each as well.
broken() {  # broken NAME: a copy of the team's folder to break
  rm -rf "$work/$1"
  cp -r "$S" "$work/$1"
  team_file "$work/$1" "$work/team-$1.yaml"
}
broken tampered
sed -i 's|<allow_unauthenticated_participants>false<|<allow_unauthenticated_participants>true<|' \
  "$work/tampered/governance.p7s"
broken other-ca
smime_sign "$S/agent-1/permissions.xml" "$work/other-ca/agent-1/permissions.p7s" \
  "$R/permissions_ca.cert.pem" "$R/ca/permissions_ca.key.pem"
broken expired
openssl req -new -key "$S/agent-1/key.pem" -subj "/O=haul-sec-test/CN=agent-1" -out "$work/e.csr"
openssl x509 -req -in "$work/e.csr" -CA "$S/identity_ca.cert.pem" -CAkey "$S/ca/identity_ca.key.pem" \
  -set_serial 99 -days -1 -out "$work/expired/agent-1/cert.pem" 2>/dev/null
check_refused() {  # check_refused NAME EXPECTED_TEXT
  local status=0
  timeout 20 "$agent" --config "$work/team-$1.yaml" --robot 1 --can unixbus:sec \
    >"$work/agent-$1.log" 2>&1 || status=$?
  echo "--- $1: haul-agent exit $status"; grep "haul-agent: " "$work/agent-$1.log" | tail -n 1
  [[ $status -eq 1 ]] || fail "$1: haul-agent exited $status, not 1"
  grep -qF "$2" "$work/agent-$1.log" || fail "$1: the error does not say '$2'"
  status=0
  timeout 20 "$probe" send --config "$work/team-$1.yaml" --role agent-1 --topic status:1 \
    --seconds 0.5 --no-file-checks >"$work/probe-$1.log" 2>&1 || status=$?
  [[ $status -eq 4 ]] || fail "$1: Fast DDS alone accepted the files (probe exit $status)"
  echo "    Fast DDS alone: $(sed 's/\x1b\[[0-9;]*m//g' "$work/probe-$1.log" |
    grep -o "[A-Z_]* Error\] .*" | head -n 1 | cut -c1-160)"
}
check_refused tampered "$work/tampered/governance.p7s: signature does not verify against the permissions CA $work/tampered/permissions_ca.cert.pem: the document was changed after it was signed"
check_refused other-ca "$work/other-ca/agent-1/permissions.p7s: signature does not verify against the permissions CA $work/other-ca/permissions_ca.cert.pem: it was not signed by that CA"
check_refused expired "$work/expired/agent-1/cert.pem: certificate expired on "
echo "security_test: PASSED"
