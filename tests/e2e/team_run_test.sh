#!/usr/bin/env bash
# End-to-end: haul-launch runs the Experiment 3 team (haul-sim, four haul-agents, the bridge,
# haul-planner) and the report must show the goal reached within 2 cm, no collision, max
# inter-robot error under 2 cm, no process crashed and every process stopped.
#   team_run_test.sh userspace LAUNCH TEAM SCENARIO   # on the userspace CAN bus (unixbus)
#   team_run_test.sh vcan LAUNCH TEAM SCENARIO        # on a real vcan0: the host's, or in a
#                                                     # QEMU guest (tests/vcan/run_in_vcan.sh)
# The vcan run is the same team and scenario, only the bus differs; in a guest the report is
# written on the guest's own disk and copied out at the end (HAUL_VCAN_SHARE), and its timing
# figures are the guest's virtual clock's, not the host's.
# Runs inside a private network namespace when it may, so no traffic leaves the machine.
#   team_run_test.sh MODE LAUNCH TEAM SCENARIO KEEP_DIR  # the report kept in KEEP_DIR
set -euo pipefail
mode=$1 launch=$2 team=$3 scenario=$4 keep=${5:-}
here=$(cd "$(dirname "$0")" && pwd)
if [[ -n $keep && $mode != vcan-inside ]]; then
  rm -rf "$keep"
  mkdir -p "$keep"
  out=$(cd "$keep" && pwd)
else
  out=$(mktemp -d /tmp/haul-e2e.XXXXXX)
fi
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
  HAUL_VCAN_TIMEOUT_S=${HAUL_VCAN_TIMEOUT_S:-600} HAUL_VCAN_SHARE=$out \
    bash "$here/../vcan/run_in_vcan.sh" bash "$0" vcan-inside "$launch" "$team" "$scenario" "$out"
}

# In the guest (or on the host's vcan0): the run, its report on a local disk, then copied to OUT.
run_inside() {
  local out=$1 local_out
  local_out=$(mktemp -d /tmp/haul-e2e-inside.XXXXXX)
  "$launch" --config "$team" --scenario "$scenario" --out "$local_out" --bus socketcan:vcan0 \
    --timeout-s 120 | tee "$local_out/stdout.txt" || true
  # Every process stopped: nothing of this run is left (checked where they ran).
  if pgrep -f -- "--out $local_out" >/dev/null; then
    echo "team_run_test: processes of the run are still running" >"$local_out/leftover.txt"
  fi
  # Where the figures come from: in QEMU (icount) every time is the guest's virtual clock, an
  # ideal ~1 GIPS CPU's, not the host's and not a robot's.
  local clock=host
  [[ ${HAUL_VCAN_GUEST:-} == qemu ]] && clock="guest virtual (QEMU icount, 1 ns per instruction)"
  [[ ${HAUL_VCAN_GUEST:-} == uml ]] && clock="guest (user-mode Linux)"
  printf '{"bus": "socketcan:vcan0", "kernel": "%s", "clock": "%s"}\n' "$(uname -r)" "$clock" \
    >"$local_out/where.json"
  cp -a "$local_out/." "$out/"
  sed -i "s|$local_out|$out|g" "$out/stdout.txt"
  sync
}

case $mode in
  userspace) run_userspace "$@" || true ;;
  vcan) run_vcan || true ;;
  vcan-inside)
    trap - EXIT
    run_inside "$5"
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
[[ -s $out/where.json ]] && echo "team_run_test: timing figures are $(jq -r .clock "$out/where.json")'s"
# Every process stopped: nothing of this run is left.
if pgrep -f -- "--out $out" >/dev/null || pgrep -f -- "e2e-$$" >/dev/null ||
   [[ -e $out/leftover.txt ]]; then
  echo "team_run_test: FAILED: processes of the run are still running"; exit 1
fi
trap - EXIT
if [[ -n $keep ]]; then
  echo "team_run_test: report kept in $out"
else
  rm -rf "$out"
fi
echo "team_run_test: PASSED ($mode)"
