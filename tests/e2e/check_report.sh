#!/usr/bin/env bash
# check_report.sh DIR GOAL_M INTER_ROBOT_M: asserts what a haul-launch report says, naming the
# first criterion missed. Used by the end-to-end and hardware-in-the-loop tests.
set -euo pipefail
dir=$1 goal_m=$2 inter_m=$3
m=$dir/metrics.json
fail() { echo "check_report: FAILED: $*"; exit 1; }
[[ -s $m ]] || fail "no $m"
[[ -s $dir/paths.svg ]] || fail "no $dir/paths.svg"
[[ -d $dir/logs ]] || fail "no $dir/logs"
jq -e . "$m" >/dev/null || fail "$m is not JSON"
for key in scenario method robots obstacles steps reached_goal distance_to_goal_m avg_deviation_m \
           max_inter_robot_error_m mean_inter_robot_error_m path_length_m min_clearance_m \
           collision_free solves solve_time_ms path e2e_latency_ms; do
  jq -e "has(\"$key\")" "$m" >/dev/null || fail "metrics.json has no key $key"
done
jq -e '.e2e_latency_ms | has("median") and has("p99")' "$m" >/dev/null ||
  fail "e2e_latency_ms lacks median or p99"
jq -e '.reached_goal == true' "$m" >/dev/null || fail "reached_goal is not true"
jq -e ".distance_to_goal_m <= $goal_m" "$m" >/dev/null ||
  fail "distance to goal $(jq .distance_to_goal_m "$m") m > $goal_m m"
jq -e '.collision_free == true' "$m" >/dev/null || fail "not collision-free"
jq -e ".max_inter_robot_error_m < $inter_m" "$m" >/dev/null ||
  fail "max inter-robot error $(jq .max_inter_robot_error_m "$m") m >= $inter_m m"
jq -e '.any_process_crashed == false' "$m" >/dev/null ||
  fail "a process crashed: $(jq -c '.processes' "$m")"
jq -e '.planner_exit_code == 0' "$m" >/dev/null || fail "planner exit $(jq .planner_exit_code "$m")"
jq -e '.e2e_samples > 0' "$m" >/dev/null || fail "no end-to-end latency samples"
echo "check_report: PASSED: goal $(jq .distance_to_goal_m "$m") m, inter-robot $(jq .max_inter_robot_error_m "$m") m, e2e p99 $(jq .e2e_latency_ms.p99 "$m") ms"
