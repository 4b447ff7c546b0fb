#!/usr/bin/env bash
# End-to-end: haul-launch runs the Experiment 3 team (haul-sim, four haul-agents, the bridge,
# haul-planner) and the report must show the goal reached within 2 cm, no collision, max
# inter-robot error under 2 cm, no process crashed and every process stopped.
#   team_run_test.sh userspace LAUNCH TEAM SCENARIO   # on the userspace CAN bus (unixbus)
#   team_run_test.sh vcan LAUNCH TEAM SCENARIO        # on a real vcan0, in UML when needed
# Runs inside a private network namespace when it may, so no traffic leaves the machine.
set -euo pipefail
mode=$1 launch=$2 team=$3 scenario=$4
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d /tmp/haul-e2e.XXXXXX)
# Kept when the test fails, for its logs.
trap 'echo "team_run_test: report and logs kept in $out"' EXIT

run_userspace() {
  if [[ "${HAUL_IN_NETNS:-}" != 1 ]] && unshare -n true 2>/dev/null; then
    HAUL_IN_NETNS=1 exec unshare -n bash "$0" "$@"
  fi
  if [[ "${HAUL_IN_NETNS:-}" == 1 ]]; then
    ip link set lo up
  fi
  "$launch" --config "$team" --scenario "$scenario" --out "$out" --bus "unixbus:e2e-$$" \
    --timeout-s 120 | tee "$out/stdout.txt"
}

run_vcan() {
  # The guest runs this script again in "inside" mode on a real vcan0.
  HAUL_VCAN_TIMEOUT_S=${HAUL_VCAN_TIMEOUT_S:-400} \
    bash "$here/../vcan/run_in_vcan.sh" bash "$0" vcan-inside "$launch" "$team" "$scenario" "$out"
}

case $mode in
  userspace) run_userspace "$@" || true ;;
  vcan) run_vcan || true ;;
  vcan-inside)
    out=$5
    trap - EXIT
    "$launch" --config "$team" --scenario "$scenario" --out "$out" --bus socketcan:vcan0 \
      --timeout-s 300 | tee "$out/stdout.txt" || true
    exit 0 ;;
  *) echo "usage: team_run_test.sh userspace|vcan LAUNCH TEAM SCENARIO" >&2; exit 2 ;;
esac

[[ -s $out/stdout.txt ]] || { echo "team_run_test: FAILED: haul-launch printed nothing"; exit 1; }
last=$(tail -n 1 "$out/stdout.txt")
[[ $last == "report: $out" ]] || { echo "team_run_test: FAILED: last line is '$last'"; exit 1; }
if [[ $mode == vcan ]]; then
  grep -q "on socketcan:vcan0" "$out/stdout.txt" || {
    echo "team_run_test: FAILED: the run was not on vcan0"; exit 1; }
fi
bash "$here/check_report.sh" "$out" 0.02 0.02
# Every process stopped: nothing of this run is left.
if pgrep -f -- "--out $out" >/dev/null || pgrep -f -- "e2e-$$" >/dev/null; then
  echo "team_run_test: FAILED: processes of the run are still running"; exit 1
fi
trap - EXIT
rm -rf "$out"
echo "team_run_test: PASSED ($mode)"
