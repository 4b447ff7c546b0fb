#!/usr/bin/env bash
# The drills that involve the CAN side, on a real vcan0 (the host's, or a QEMU guest's: see
# tests/vcan/run_in_vcan.sh), with the same drill files, team and scenario as on the userspace
# bus and the same criteria; only the bus differs. For the flood drill vcan0 is given a real
# bus's bandwidth and a CAN device's short transmit queue (tc tbf: 500 kbit/s counted as 16-byte
# frames, 128 frames queued: haul-can@'s txqueuelen), so the flood fills it as on a robot. Besides every drill passing, the
# flood drill must show what only real SocketCAN gives: error frames delivered to the agents
# (CAN_RAW_ERR_FILTER), a full transmit queue (ENOBUFS, counted as back pressure) and the
# can-raw filters (no foreign frame reached any agent, while the bus carried the flood).
# Reports (each drill's metrics.json, paths.svg, logs, drills.json) are kept in REPORT_DIR.
#   run_drills_vcan.sh HAUL_DRILL REPORT_DIR DRILL...
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "run_drills_vcan: FAILED: $*"; exit 1; }

# One haul-drill run of the drills named; the flood alone on the shaped bus (below).
run_some() {
  local drill=$1 out=$2 json=$3
  shift 3
  local args=()
  for d in "$@"; do args+=(--drill "$d"); done
  "$drill" "${args[@]}" --bus socketcan:vcan0 --out "$out" --json "$json" >>"$out/stdout.txt" 2>&1
}

inside() {
  local drill=$1 out=$2
  shift 2
  local local_out status=0 flood=() others=()
  local_out=$(mktemp -d /tmp/haul-drills-vcan.XXXXXX)
  for d in "$@"; do
    if [[ $d == can_flood_drop ]]; then flood+=("$d"); else others+=("$d"); fi
  done
  # The simulator plays every controller through one socket, in bursts a real bus's separate
  # controllers never make: so only the flood drill gets the shaped bus.
  if [[ ${#others[@]} -gt 0 ]]; then
    run_some "$drill" "$local_out" "$local_out/others.json" "${others[@]}" || status=$?
  fi
  if [[ ${#flood[@]} -gt 0 ]]; then
    tc qdisc replace dev vcan0 root tbf rate 500kbit burst 32 limit 2048
    tc qdisc show dev vcan0 >"$local_out/qdisc.txt"
    run_some "$drill" "$local_out" "$local_out/flood.json" "${flood[@]}" || status=$?
    tc -s qdisc show dev vcan0 >>"$local_out/qdisc.txt"
    tc qdisc del dev vcan0 root
  fi
  local parts=()
  for f in "$local_out/others.json" "$local_out/flood.json"; do [[ -s $f ]] && parts+=("$f"); done
  [[ ${#parts[@]} -gt 0 ]] && jq -s add "${parts[@]}" >"$local_out/drills.json"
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
