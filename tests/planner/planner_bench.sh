#!/usr/bin/env bash
# Benchmark of haul-planner at its control rate (50 Hz) over DDS: for each team size, a ring of
# robots (radius 1 m) under the payload driven by haul-fake-team toward a goal 5 m away with the
# shipped planner settings (20 steps of 8 s, paper-table), for DURATION seconds; prints the
# planner's own summary (tick and solve median/p99, overruns, CPU of the planner process).
#   usage: planner_bench.sh HAUL_PLANNER HAUL_FAKE_TEAM PROFILES_XML [DURATION_S] [SIZES...]
set -euo pipefail
planner=$1
team=$2
profiles=$(realpath "$3")
duration=${4:-10}
shift $(($# < 4 ? $# : 4))
sizes=("$@")
[[ ${#sizes[@]} -gt 0 ]] || sizes=(4 16)

if [[ "${HAUL_IN_NETNS:-}" != 1 ]] && unshare -n true 2>/dev/null; then
  export HAUL_IN_NETNS=1
  exec unshare -n bash "$0" "$planner" "$team" "$profiles" "$duration" "${sizes[@]}"
fi
[[ "${HAUL_IN_NETNS:-}" == 1 ]] && ip link set lo up

work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
domain=$((RANDOM % 200 + 1))

# Fast DDS keeps at most 10 instances (robot ids) per keyed reader and writer by default, so a
# team of more than 10 robots needs max_instances raised; haul_profiles.xml does not do that
# yet, so the benchmark runs on a copy that does (same QoS otherwise).
sed 's|</historyQos>|</historyQos><resourceLimitsQos><max_samples>256</max_samples><max_instances>128</max_instances><max_samples_per_instance>2</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos>|' \
  "$profiles" >"$work/profiles.xml"
profiles=$work/profiles.xml

for n in "${sizes[@]}"; do
  {
    echo "team_name: ring$n"
    echo "payload: {mocap_body: payload}"
    echo "dds: {profiles_file: $profiles}"
    echo "robots:"
    for ((i = 1; i <= n; i++)); do
      awk -v i="$i" -v n="$n" 'BEGIN {
        a = 2 * 3.14159265358979 * (i - 1) / n
        printf "  - {id: %d, mocap_body: robot%d, formation: {x_m: %.6f, y_m: %.6f},\n", i, i, cos(a), sin(a)
        printf "     can: {interface: vcan0, left_node_id: %d, right_node_id: %d}}\n", 2 * i - 1, 2 * i
      }'
    done
    echo "planner: {goal: [5.0, 0.0, 0.0], system_radius_m: 1.3, start_timeout_s: 5}"
  } >"$work/ring$n.yaml"
  timeout $((duration + 20)) "$team" --config "$work/ring$n.yaml" --domain "$domain" \
    --duration-s $((duration + 15)) >"$work/team$n.log" 2>&1 &
  team_pid=$!
  rc=0
  timeout $((duration + 15)) "$planner" --config "$work/ring$n.yaml" --domain "$domain" \
    --max-duration-s "$duration" >"$work/planner$n.log" 2>&1 || rc=$?
  kill -TERM "$team_pid" 2>/dev/null || true
  wait "$team_pid" || true
  echo "planner_bench: $n robots, 50 Hz, ${duration} s (planner exit $rc: $(sed -n 's/^haul-planner: exit [0-9]*: //p' "$work/planner$n.log"))"
  grep "haul-planner: summary" "$work/planner$n.log" || { cat "$work/planner$n.log"; exit 1; }
  domain=$((domain % 200 + 1))
done
