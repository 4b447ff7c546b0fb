#!/usr/bin/env bash
# Runs haul-drill on the userspace CAN bus in a private network namespace (loopback only) and
# asserts its JSON: one object per drill file with the documented keys, every drill passed.
#   run_drills.sh HAUL_DRILL [haul-drill args...]   (default: --all)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../lib/private_netns.sh"
haul_private_netns run_drills "$@"
drill=$1
shift
[[ $# -gt 0 ]] || set -- --all
out=$(mktemp -d /tmp/haul-drills.XXXXXX)
trap 'echo "run_drills: reports kept in $out"' EXIT
status=0
"$drill" "$@" --out "$out" --json "$out/drills.json" | tee "$out/stdout.txt" || status=$?
fail() { echo "run_drills: FAILED: $*"; exit 1; }
[[ -s $out/drills.json ]] || fail "no $out/drills.json"
jq -e 'type == "array" and length > 0' "$out/drills.json" >/dev/null || fail "not a list"
for key in drill passed missed detect_s safe_s recover_s distance_to_goal_m min_clearance_m \
           max_inter_robot_error_m; do
  jq -e "all(.[]; has(\"$key\"))" "$out/drills.json" >/dev/null || fail "an object lacks $key"
done
if [[ " $* " == *" --all "* ]]; then
  files=$(ls "$here"/*.yaml | wc -l)
  [[ $(jq length "$out/drills.json") == "$files" ]] || fail "not one result per drill file"
fi
failed=$(jq -r '.[] | select(.passed | not) | "\(.drill): \(.missed | join("; "))"' "$out/drills.json")
[[ -z $failed ]] || fail "drills failed:"$'\n'"$failed"
[[ $status == 0 ]] || fail "haul-drill exit $status with every drill passed"
trap - EXIT
rm -rf "$out"
echo "run_drills: PASSED"
