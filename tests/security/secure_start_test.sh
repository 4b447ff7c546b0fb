#!/usr/bin/env bash
# Secure team starts, N in a row (haul-secure-start): the simulated Experiment 3 team's eight
# participants (planner, four agents, bridge, two monitors), each with its own identity from a
# folder made by haul-security, started at once; every pair must authenticate and every topic
# be heard within 10 s, every time. Inside a private network namespace when it may.
#   usage: secure_start_test.sh HAUL_SECURE_START HAUL_SECURITY TEAM [STARTS (20)] [LIMIT_S (10)]
set -euo pipefail
tool=$1 security=$2 team=$3 starts=${4:-20} limit_s=${5:-10}
here=$(cd "$(dirname "$0")" && pwd)

source "$here/../lib/private_netns.sh"
haul_private_netns secure_start_test "$@"

work=$(mktemp -d /tmp/haul-secure-start.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "secure_start_test: FAILED: $*"; exit 1; }

team_dir=$(cd "$(dirname "$team")" && pwd)
profiles=$(sed -n 's/^  profiles_file: *//p' "$team")
profiles=$(cd "$team_dir" && realpath "$profiles")
robots=$(sed -n 's/^  - id: *//p' "$team" | paste -sd,)
[[ -n $robots && -f $profiles ]] || fail "cannot read dds.profiles_file and the robot ids from $team"
domain=$((RANDOM % 200 + 1))  # a domain of its own: concurrent runs do not cross-talk
bash "$security" team "$work/security" --domain "$domain" --robots "$robots" --team start \
  >/dev/null
sed -e "s|^  profiles_file: .*|  profiles_file: $profiles\n  security: {enabled: true, dir: $work/security}|" \
  -e "s|^  domain_id: .*|  domain_id: $domain|" "$team" >"$work/team.yaml"
fastdds shm clean >/dev/null 2>&1 || true
"$tool" --config "$work/team.yaml" --starts "$starts" --limit-s "$limit_s" ||
  fail "a secure start did not complete within $limit_s s (above)"
echo "secure_start_test: PASSED"
