#!/usr/bin/env bash
# What DDS Security costs the whole team: the Experiment 3 mission through the real processes
# (haul-launch) twice in one go, without and then with dds.security on (a folder made by
# haul-security for the team's domain and robots), the same scenario and bus. Both missions
# must pass check_report.sh (goal within 2 cm, no collision, inter-robot error under 2 cm, no
# crash); the end-to-end latency (mocap frame sent to the first CAN frame of a command computed
# from it) of both and their ratio are printed, and written to OUT/security_cost.json when OUT
# is given. Runnable by hand as a benchmark:
#   security_cost_test.sh LAUNCH TEAM SCENARIO [OUT]
# Inside a private network namespace when it may; about 70 s.
set -euo pipefail
launch=$1 team=$2 scenario=$3 out=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)

source "$here/../lib/private_netns.sh"
haul_private_netns security_cost_test "$@"

work=$(mktemp -d /tmp/haul-security-cost.XXXXXX)
trap 'echo "security_cost_test: reports and logs kept in $work"' EXIT
fail() { echo "security_cost_test: FAILED: $*"; exit 1; }

# The team file twice, with absolute paths: as it is, and with the one switch on.
team_dir=$(cd "$(dirname "$team")" && pwd)
profiles=$(sed -n 's/^  profiles_file: *//p' "$team")
profiles=$(cd "$team_dir" && realpath "$profiles")
robots=$(sed -n 's/^  - id: *//p' "$team" | paste -sd,)
[[ -n $robots && -f $profiles ]] || fail "cannot read dds.profiles_file and the robot ids from $team"
! grep -q "^  start_timeout_s:" "$team" || fail "$team sets planner.start_timeout_s already"
# A domain of its own: Fast DDS's shared memory (/dev/shm) crosses network namespaces, so a
# concurrent run on the team file's domain would otherwise be heard.
domain=$((RANDOM % 200 + 1))
# Both wait up to 30 s for the team (planner.start_timeout_s, 10 s by default): on a loaded
# 2-core host the authentication handshakes of eight participants have taken over 10 s. The
# wait is not part of the latency measured.
plain() {
  sed -e "s|^  profiles_file: .*|  profiles_file: $profiles|" -e "s|^  domain_id: .*|  domain_id: $domain|" \
    -e "s|^planner:$|planner:\n  start_timeout_s: 30.0|" "$team"
}
plain >"$work/team_plain.yaml"
plain | sed "s|^  profiles_file: .*|&\n  security: {enabled: true, dir: $work/security}|" \
  >"$work/team_secure.yaml"
bash "$root/deploy/security/haul-security" team "$work/security" --domain "$domain" \
  --robots "$robots" --team e2e >/dev/null

mission() {  # mission NAME: one mission, its report in $work/NAME; false when it failed
  echo "--- $1"
  rm -rf "${work:?}/$1"
  fastdds shm clean >/dev/null 2>&1 || true
  "$launch" --config "$work/team_$1.yaml" --scenario "$scenario" --out "$work/$1" \
    --bus "unixbus:cost-$1-$$" --timeout-s 120 | tee "$work/$1.txt" | tail -n 12 || true
  [[ $(tail -n 1 "$work/$1.txt") == "report: $work/$1" ]] || fail "$1: haul-launch did not finish"
  bash "$here/check_report.sh" "$work/$1" 0.02 0.02
}
# One go each: a failed mission fails the test.
mission plain || fail "plain: the mission failed"
mission secure || fail "secure: the mission failed"
grep -q "security: {enabled: true" "$work/team_secure.yaml" || fail "security was not on"
# Every secure process said whose identity it used: none ran without security.
for log in "$work"/secure/logs/haul-agent-*.log "$work/secure/logs/haul-planner.log"; do
  ! grep -q "SECURITY Error" "$log" || fail "$(basename "$log") logged a security error"
done

m() { jq -r "$2" "$work/$1/metrics.json"; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b / a }'; }
pm=$(m plain .e2e_latency_ms.median) pp=$(m plain .e2e_latency_ms.p99)
sm=$(m secure .e2e_latency_ms.median) sp=$(m secure .e2e_latency_ms.p99)
printf 'security cost: e2e latency median %.3f -> %.3f ms (x%s), p99 %.3f -> %.3f ms (x%s); %s and %s samples\n' \
  "$pm" "$sm" "$(ratio "$pm" "$sm")" "$pp" "$sp" "$(ratio "$pp" "$sp")" \
  "$(m plain .e2e_samples)" "$(m secure .e2e_samples)"
if [[ -n $out ]]; then
  mkdir -p "$out"
  jq -n --argjson plain "$(jq .e2e_latency_ms "$work/plain/metrics.json")" \
    --argjson secure "$(jq .e2e_latency_ms "$work/secure/metrics.json")" \
    '{plain: $plain, secure: $secure,
      median_ratio: ($secure.median / $plain.median), p99_ratio: ($secure.p99 / $plain.p99)}' \
    >"$out/security_cost.json"
  echo "written: $out/security_cost.json"
fi
trap - EXIT
rm -rf "$work"
echo "security_cost_test: PASSED"
