#!/usr/bin/env bash
# Tracking under a push: Experiment 3's disturbance (sim/scenarios/exp3_disturbance.yaml, the
# payload pushed 40 cm sideways at 10 s) through the real processes (haul-launch), RUNS times,
# and, when BASELINE_BIN_DIR is given, the same with that folder's haul-sim, haul-agent,
# haul-mocap-bridge and haul-planner (for example another commit's build), interleaved in the
# same run. A shorter loop should hold the formation tighter: the figures are max inter-robot
# error, average deviation, recovery time and packet-to-CAN latency.
#
#   bash bench/e2e/disturbance.sh [BUILD_DIR [BASELINE_BIN_DIR [RUNS]]]   (defaults: build/release, none, 3)
#
# Recovery time: from the push to the last truth sample farther than 2 cm from the original path
# (the line through the first and the last payload positions): the planner steers back to its
# reference, so this is the time to get back on it. Runs in a private network namespace when it
# may (root), on the userspace CAN bus.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build/release}" && pwd)
baseline=${2:-}
runs=${3:-3}
launch=$build/bench/haul-launch
[[ -x $launch ]] || { echo "disturbance.sh: no $launch: build first (cmake --build --preset release)" >&2; exit 2; }
[[ -z $baseline || -x $baseline/haul-planner ]] || { echo "disturbance.sh: BASELINE_BIN_DIR $baseline has no haul-planner" >&2; exit 2; }
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "disturbance.sh: RUNS must be a whole number >= 1, got '$runs'" >&2; exit 2; }
command -v jq >/dev/null || { echo "disturbance.sh: needs jq (bash deploy/install-deps.sh)" >&2; exit 2; }
if [[ "${HAUL_IN_NETNS:-}" != 1 ]] && unshare -n true 2>/dev/null; then
  HAUL_IN_NETNS=1 exec unshare -n bash "$0" "$build" "$baseline" "$runs"
fi
[[ "${HAUL_IN_NETNS:-}" == 1 ]] && ip link set lo up
team=$root/sim/scenarios/exp3_team.yaml scenario=$root/sim/scenarios/exp3_disturbance.yaml
push_s=$(grep -E 'type: push' "$scenario" | head -1 | sed -E 's/.*time_s: *([0-9.]+).*/\1/' || true)
[[ $push_s =~ ^[0-9.]+$ ]] || { echo "disturbance.sh: $scenario: no push event with a time_s" >&2; exit 2; }
out=$(mktemp -d /tmp/haul-disturbance.XXXXXX)

# Seconds from the push to the last sample more than 2 cm off the original path (the line from
# the first to the last payload position): how long the team took to get back on it.
recovery_s() {
  awk -F, -v push="$push_s" 'NR == 2 { x0 = $2; y0 = $3 }
    NR > 1 { t[NR] = $1; x[NR] = $2; y[NR] = $3; n = NR }
    END { dx = x[n] - x0; dy = y[n] - y0; len = sqrt(dx * dx + dy * dy); last = push
      for (k = 2; k <= n; ++k) {
        d = ((x[k] - x0) * dy - (y[k] - y0) * dx) / len; if (d < 0) d = -d
        if (t[k] >= push && d > 0.02) last = t[k]
      }
      printf "%.2f", last - push }' "$1"
}

builds=("this:")
[[ -n $baseline ]] && builds+=("baseline:$baseline")
for k in $(seq 1 "$runs"); do
  for b in "${builds[@]}"; do
    name=${b%%:*} bin=${b#*:}
    echo "disturbance.sh: run $k of $runs, $name build ..." >&2
    args=(--config "$team" --scenario "$scenario" --out "$out/$name-$k" --bus "unixbus:dist$$-$name-$k" --timeout-s 120)
    [[ -n $bin ]] && args+=(--bin-dir "$bin")
    "$launch" "${args[@]}" >"$out/$name-$k.txt" 2>&1 || true
  done
done

echo
echo "| build | run | reached goal | distance to goal m | max inter-robot error m | avg deviation m | recovery s | packet to CAN ms median / p99 |"
echo "|---|---|---|---|---|---|---|---|"
for b in "${builds[@]}"; do
  name=${b%%:*}
  for k in $(seq 1 "$runs"); do
    m=$out/$name-$k/metrics.json
    if [[ ! -s $m ]]; then echo "| $name | $k | no report (see $out/$name-$k.txt) ||||||"; continue; fi
    echo "| $name | $k | $(jq -r .reached_goal "$m") | $(jq -r '.distance_to_goal_m * 10000 | round / 10000' "$m") | $(jq -r '.max_inter_robot_error_m * 10000 | round / 10000' "$m") | $(jq -r '.avg_deviation_m * 10000 | round / 10000' "$m") | $(recovery_s "$out/$name-$k/logs/truth.csv") | $(jq -r '[.e2e_latency_ms.median, .e2e_latency_ms.p99] | map(if . == null then "?" else (. * 1000 | round / 1000 | tostring) end) | join(" / ")' "$m") |"
  done
done
echo
echo "host load average: $(cut -d' ' -f1-3 /proc/loadavg); reports in $out"
