#!/usr/bin/env bash
# The drills that involve the CAN side, on a real vcan0 (the host's, or a QEMU guest's: see
# tests/vcan/run_in_vcan.sh), with the same drill files, team and scenario as on the userspace
# bus and the same criteria; only the bus differs. vcan0 is given a 1 Mbit/s CAN bus's
# bandwidth and a real CAN device's short transmit queue (tc tbf: 16-byte frames at 1 Mbit/s,
# 10 frames queued), so the flood fills it as on a robot. Besides every drill passing, the
# flood drill must show what only real SocketCAN gives: error frames delivered to the agents
# (CAN_RAW_ERR_FILTER), a full transmit queue (ENOBUFS, counted as back pressure) and the
# can-raw filters (no foreign frame reached any agent, while the bus carried the flood).
# Reports (each drill's metrics.json, paths.svg, logs, drills.json) are kept in REPORT_DIR.
#   run_drills_vcan.sh HAUL_DRILL REPORT_DIR DRILL...
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "run_drills_vcan: FAILED: $*"; exit 1; }

inside() {
  local drill=$1 out=$2
  shift 2
  local local_out args=()
  local_out=$(mktemp -d /tmp/haul-drills-vcan.XXXXXX)
  tc qdisc replace dev vcan0 root tbf rate 500kbit burst 32 limit 160
  tc qdisc show dev vcan0 >"$local_out/qdisc.txt"
  for d in "$@"; do args+=(--drill "$d"); done
  local status=0
  "$drill" "${args[@]}" --bus socketcan:vcan0 --out "$local_out" --json "$local_out/drills.json" \
    >"$local_out/stdout.txt" 2>&1 || status=$?
  tc -s qdisc show dev vcan0 >>"$local_out/qdisc.txt"
  cp -a "$local_out/." "$out/"
  sync
  cat "$out/stdout.txt"
  return $status
}

if [[ ${1:-} == --inside ]]; then
  shift
  inside "$@"
  exit
fi

[[ $# -ge 3 ]] || { echo "usage: run_drills_vcan.sh HAUL_DRILL REPORT_DIR DRILL..." >&2; exit 2; }
drill=$1 out=$2
shift 2
rm -rf "$out"
mkdir -p "$out"
out=$(cd "$out" && pwd)
status=0
HAUL_VCAN_SHARE=$out HAUL_VCAN_TIMEOUT_S=${HAUL_VCAN_TIMEOUT_S:-1500} \
  bash "$here/../vcan/run_in_vcan.sh" bash "$0" --inside "$drill" "$out" "$@" || status=$?
echo "run_drills_vcan: reports in $out"
[[ -s $out/drills.json ]] || fail "no $out/drills.json"
[[ $(jq length "$out/drills.json") == $# ]] || fail "not one result per drill"
jq -e 'all(.[]; .bus | startswith("socketcan:"))' "$out/drills.json" >/dev/null 2>&1 ||
  grep -q "socketcan:vcan0" "$out/stdout.txt" || fail "the drills did not run on socketcan:vcan0"
failed=$(jq -r '.[] | select(.passed | not) | "\(.drill): \(.missed | join("; "))"' "$out/drills.json")
[[ -z $failed ]] || fail "drills failed:"$'\n'"$failed"
[[ $status == 0 ]] || fail "haul-drill exit $status with every drill passed"
if [[ " $* " == *" can_flood_drop "* ]]; then
  python3 "$here/flood_exercised.py" "$out/can_flood_drop" || fail "the flood did not exercise SocketCAN"
fi
echo "run_drills_vcan: PASSED"
