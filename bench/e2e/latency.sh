#!/usr/bin/env bash
# End-to-end latency benchmark: from a mocap packet leaving haul-sim to the CAN frame an agent
# wrote for the command computed from it, hop by hop (metrics.json latency_breakdown_ms),
# through the real processes (haul-launch), for 4 and 16 robots at 50 Hz control and 120 Hz
# mocap, with every process's CPU use and the issue-15 targets judged. One mission per team
# size, in the same run.
#
#   bash bench/e2e/latency.sh [BUILD_DIR [BASELINE_BIN_DIR]]   (default build/release)
#
# BASELINE_BIN_DIR: a folder with another build's haul-sim, haul-agent, haul-mocap-bridge and
# haul-planner (for example the commit before a change), run in the same session, each mission
# after this build's. Its processes may not stamp the hops (before issue 15 they did not): then
# only its e2e row and its CPU figures are filled.
#
# Runs in a private network namespace when it may (root), on the userspace CAN bus. Prints
# progress, then a table; the reports stay in the folder it names at the end.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build/release}" && pwd)
baseline=${2:-}
launch=$build/bench/haul-launch
[[ -z $baseline || -x $baseline/haul-planner ]] || { echo "latency.sh: BASELINE_BIN_DIR $baseline has no haul-planner" >&2; exit 2; }
[[ -x $launch ]] || { echo "latency.sh: no $launch: build first (cmake --build --preset release)" >&2; exit 2; }
command -v jq >/dev/null || { echo "latency.sh: needs jq (bash deploy/install-deps.sh)" >&2; exit 2; }
if [[ "${HAUL_IN_NETNS:-}" != 1 ]] && unshare -n true 2>/dev/null; then
  HAUL_IN_NETNS=1 exec unshare -n bash "$0" "$build" "$baseline"
fi
if [[ "${HAUL_IN_NETNS:-}" == 1 ]]; then
  ip link set lo up
fi
out=$(mktemp -d /tmp/haul-e2e-latency.XXXXXX)
r3() { jq -r "$1 | if . == null then \"?\" else (. * 1000 | round / 1000 | tostring) end" "$2"; }
cases=()  # NAME-N: this-4, baseline-4, this-16, ...
builds=("this:")
[[ -n $baseline ]] && builds+=("baseline:$baseline")
for case in "4:$root/sim/scenarios/exp3_team.yaml:$root/sim/scenarios/exp3_demo.yaml" \
    "16:$here/team16.yaml:$here/demo16.yaml"; do
  IFS=: read -r n team scenario <<<"$case"
  for b in "${builds[@]}"; do
    name=${b%%:*} bin=${b#*:} c=${b%%:*}-$n
    echo "latency.sh: $n robots, $name build: running the mission (about 35 s) ..." >&2
    args=(--config "$team" --scenario "$scenario" --out "$out/$c" --bus "unixbus:lat$$-$c"
      --timeout-s 120 --planner-arg --summary-json --planner-arg "$out/$c.planner.json")
    [[ -n $bin ]] && args+=(--bin-dir "$bin")
    "$launch" "${args[@]}" >"$out/$c.txt" 2>&1 || true
    if [[ ! -s $out/$c/metrics.json ]]; then
      echo "latency.sh: $c: no report (see $out/$c.txt)" >&2
      continue
    fi
    cases+=("$c")
  done
done

# Table 1: the whole way and each hop (metrics.json latency_breakdown_ms), per team size.
header="| hop (ms) |" rule="|---|"
for c in "${cases[@]}"; do header+=" ${c%-*} build, ${c##*-} robots: median / p90 / p99 |"; rule+="---|"; done
echo; echo "$header"; echo "$rule"
row="| e2e, every command traced |"
for c in "${cases[@]}"; do
  m=$out/$c/metrics.json
  row+=" $(r3 .e2e_latency_ms.median "$m") / $(r3 .e2e_latency_ms.p90 "$m") / $(r3 .e2e_latency_ms.p99 "$m") |"
done
echo "$row"
for hop in total sim_to_bridge bridge dds_mocap wait_for_tick planner_tick dds_command agent; do
  row="| $hop |"
  for c in "${cases[@]}"; do
    m=$out/$c/metrics.json
    row+=" $(r3 ".latency_breakdown_ms.$hop.median" "$m") / $(r3 ".latency_breakdown_ms.$hop.p90" "$m") / $(r3 ".latency_breakdown_ms.$hop.p99" "$m") |"
  done
  echo "$row"
done

# Table 2: the mission and every process's CPU use (haul-launch's wait4 figures).
echo
echo "| build | robots | commands traced (with every stamp) | reached goal | distance to goal m | planner tick ms median / p99 | CPU % of one core: planner / bridge / sim / agents mean (max) |"
echo "|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  m=$out/$c/metrics.json p=$out/$c.planner.json
  cpu() { jq -r "[.processes[] | select(.name | test(\"$1\")) | .cpu_percent_of_one_core] | if length == 0 then \"?\" else ($2 | . * 10 | round / 10) end" "$m"; }
  echo "| ${c%-*} | ${c##*-} | $(jq -r .e2e_samples "$m") ($(jq -r .latency_breakdown_samples "$m")) | $(jq -r .reached_goal "$m") | $(r3 .distance_to_goal_m "$m") | $(r3 .tick_ms.median "$p") / $(r3 .tick_ms.p99 "$p") | $(cpu '^haul-planner$' max) / $(cpu '^haul-mocap-bridge$' max) / $(cpu '^haul-sim$' max) / $(cpu '^haul-agent-' 'add / length') ($(cpu '^haul-agent-' max)) |"
done

# The issue-15 targets, each judged from the table above.
echo
target() {  # N JQ_PATH LIMIT WHAT (this build)
  local m=$out/this-$1/metrics.json v
  [[ -s $m ]] || { echo "target: $4 at $1 robots: no report"; return; }
  v=$(jq -r "$2" "$m")
  if [[ $v == null ]]; then echo "target not measured: $4 at $1 robots (no command with every stamp)"
  elif jq -e "$2 <= $3" "$m" >/dev/null; then echo "target met:    $4 at $1 robots: $v <= $3 ms"
  else echo "target missed: $4 at $1 robots: $v > $3 ms"; fi
}
target 4 .latency_breakdown_ms.total.median 1 "packet to CAN median"
target 4 .latency_breakdown_ms.total.p99 2 "packet to CAN p99"
target 16 .latency_breakdown_ms.total.p99 3 "packet to CAN p99"
for n in 4 16; do
  target "$n" .latency_breakdown_ms.bridge.p99 0.2 "bridge packet to DDS write p99"
  target "$n" .latency_breakdown_ms.agent.p99 0.5 "agent command to CAN p99"
done
echo
echo "host load average: $(cut -d' ' -f1-3 /proc/loadavg); reports (metrics.json, latency.svg) in $out"
