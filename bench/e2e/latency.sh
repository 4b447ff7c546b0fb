#!/usr/bin/env bash
# End-to-end latency benchmark: from a mocap packet leaving haul-sim to the CAN frame an agent
# wrote for the command computed from it, through the real processes (haul-launch), for 4 and
# 16 robots at 50 Hz, with the planner's CPU use. One mission per team size, in the same run.
#
#   bash bench/e2e/latency.sh [BUILD_DIR]      (default build/release; build it first)
#
# Runs in a private network namespace when it may (root), on the userspace CAN bus. Prints
# progress, then a table; the reports stay in the folder it names at the end.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build/release}" && pwd)
launch=$build/bench/haul-launch
[[ -x $launch ]] || { echo "latency.sh: no $launch: build first (cmake --build --preset release)" >&2; exit 2; }
command -v jq >/dev/null || { echo "latency.sh: needs jq (bash deploy/install-deps.sh)" >&2; exit 2; }
if [[ "${HAUL_IN_NETNS:-}" != 1 ]] && unshare -n true 2>/dev/null; then
  HAUL_IN_NETNS=1 exec unshare -n bash "$0" "$build"
fi
if [[ "${HAUL_IN_NETNS:-}" == 1 ]]; then
  ip link set lo up
fi
out=$(mktemp -d /tmp/haul-e2e-latency.XXXXXX)
rows=()
for case in "4:$root/sim/scenarios/exp3_team.yaml:$root/sim/scenarios/exp3_demo.yaml" \
    "16:$here/team16.yaml:$here/demo16.yaml"; do
  IFS=: read -r n team scenario <<<"$case"
  echo "latency.sh: $n robots: running the mission (about 35 s) ..." >&2
  "$launch" --config "$team" --scenario "$scenario" --out "$out/$n" \
    --bus "unixbus:lat$$-$n" --timeout-s 120 \
    --planner-arg --summary-json --planner-arg "$out/$n.planner.json" >"$out/$n.txt" 2>&1 || true
  m=$out/$n/metrics.json
  if [[ ! -s $m ]]; then
    rows+=("$n|no report (see $out/$n.txt)||||")
    continue
  fi
  p=$out/$n.planner.json  # haul-planner --summary-json
  cpu=$(jq -r '.cpu_percent_of_one_core * 10 | round / 10' "$p" 2>/dev/null)
  tick=$(jq -r '[.tick_ms.median, .tick_ms.p99] | map(. * 1000 | round / 1000) | join(" / ")' \
    "$p" 2>/dev/null)
  rows+=("$n|$(jq -r '[.e2e_latency_ms.median, .e2e_latency_ms.p99] | map(. * 1000 | round / 1000) | join(" / ")' "$m")|${cpu:-?}|${tick:-?}|$(jq -r .reached_goal "$m")|$(jq -r '.distance_to_goal_m * 1000 | round / 1000' "$m")")
done
echo
echo "| robots | e2e latency ms median / p99 | planner CPU % of one core | planner tick ms median / p99 | reached goal | distance to goal m |"
echo "|---|---|---|---|---|---|"
for r in "${rows[@]}"; do echo "| ${r//|/ | } |"; done
echo
echo "host load average: $(cut -d' ' -f1-3 /proc/loadavg); reports in $out"
