#!/usr/bin/env bash
# The timing-sensitive work beside a busy host, with pass rates: demo missions, the drills and
# secure team starts, each with the neighbours named running beside it the whole time.
#
#   load_test.sh [options]
#     --build DIR         the build tree to run (default: build/ci of this source tree)
#     --source DIR        the source tree whose team, scenario and drill files are used
#                         (default: this one; give an older checkout with its build to compare)
#     --tools DIR         the build whose neighbours run (default: build/ci of this tree)
#     --netns-setup CMD   run in each private network namespace before the work (builds before
#                         the shared-ring bus needed 'sysctl -qw net.unix.max_dgram_qlen=512')
#     --neighbours LIST   comma-separated, run beside the work (default cpu,team):
#                           cpu       stress-ng --cpu 2 (two busy cores' worth of CPU)
#                           team      another simulated team's missions, one after another,
#                                     in a network namespace and on a bus of its own
#                           uml       a user-mode Linux guest writing CAN frames on its vcan0
#                                     without pause (its ptrace and system-call load)
#                           dds       16 more DDS participants chattering in their own
#                                     namespace (haul-dds-rematch peers)
#                           security  secure team starts, one after another (haul-secure-start)
#                           none      nothing
#     --missions N        demo missions (default 3)
#     --drills LIST       comma-separated drill names, or all (default all)
#     --drill-rounds N    rounds of those drills (default 1)
#     --secure-starts N   secure team starts (default 10; 0: none)
#     --json FILE         the results as JSON as well
#     --keep DIR          keep every report and log under DIR
# Prints one line per run as it ends, then a table of pass rates; exit 0 when every run passed,
# 1 when one failed, 2 on bad arguments. Each run is the same as the test that owns it:
# missions as e2e_team_run_userspace_test (tests/e2e/check_report.sh: goal within 2 cm, no
# collision, inter-robot error under 2 cm, no crash), drills as drills_userspace_test (every
# criterion of the drill file), secure starts as secure_start_test (every pair authenticated
# and every topic heard within 10 s).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
build=
tools=$source_dir/build/ci
netns_setup=true
neighbours=cpu,team
missions=3
drills=all
rounds=1
secure=10
json=
keep=

usage() { echo "load_test: $*" >&2; sed -n '2,34p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
count() { [[ $2 =~ ^[0-9]+$ ]] || usage "$1: expected a count, got '$2'"; echo "$2"; }
while [[ $# -gt 0 ]]; do
  [[ $# -ge 2 ]] || usage "$1: missing value"
  case $1 in
    --build) build=$(cd "$2" && pwd) || usage "--build: no folder '$2'" ;;
    --source) source_dir=$(cd "$2" && pwd) || usage "--source: no folder '$2'" ;;
    --tools) tools=$(cd "$2" && pwd) || usage "--tools: no folder '$2'" ;;
    --netns-setup) netns_setup=$2 ;;
    --neighbours) neighbours=$2 ;;
    --missions) missions=$(count "$1" "$2") ;;
    --drills) drills=$2 ;;
    --drill-rounds) rounds=$(count "$1" "$2") ;;
    --secure-starts) secure=$(count "$1" "$2") ;;
    --json) json=$2 ;;
    --keep) keep=$2 ;;
    *) usage "unknown flag $1" ;;
  esac
  shift 2
done
build=${build:-$source_dir/build/ci}
for n in ${neighbours//,/ }; do
  case $n in cpu | team | uml | dds | security | none) ;; *) usage "--neighbours: unknown '$n'" ;; esac
done
for b in bench/haul-launch bench/haul-drill; do
  [[ -x $build/$b ]] || usage "--build: no $build/$b (build it first)"
done

work=$(mktemp -d /tmp/haul-load.XXXXXX)
results=$work/results.tsv  # kind, name, passed (1/0), seconds, why
: >"$results"
sessions=()
cleanup() {
  for s in "${sessions[@]}"; do pkill -TERM -s "$s" 2>/dev/null || true; done
  sleep 1
  for s in "${sessions[@]}"; do pkill -KILL -s "$s" 2>/dev/null || true; done
  local k s
  for k in $(seq 50); do  # a traced user-mode Linux process takes a moment to go
    for s in "${sessions[@]}"; do
      if pgrep -s "$s" >/dev/null; then pkill -KILL -s "$s" || true; sleep 0.1; continue 2; fi
    done
    break
  done
  if [[ -n $keep ]]; then mkdir -p "$keep" && cp -r "$work"/. "$keep"/; fi
  rm -rf "$work"
}
trap cleanup EXIT

source "$here/neighbours.sh"

export netns_setup

# ---- the work ----------------------------------------------------------------------------------

team=$source_dir/sim/scenarios/exp3_team.yaml
scenario=$source_dir/sim/scenarios/exp3_demo.yaml

record() {  # record KIND NAME PASSED SECONDS WHY
  printf '%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" "$5" >>"$results"
  printf 'load_test: %-7s %-22s %-4s %6.1f s %s\n' "$1" "$2" "$([[ $3 == 1 ]] && echo ok || echo FAIL)" \
    "$4" "$5"
}

run_mission() {  # run_mission K
  local out=$work/mission-$1 start=$SECONDS why=
  unshare -n bash -c 'ip link set lo up; eval "$netns_setup"; exec "$@"' _ env HAUL_UNIXBUS_DIR="$work/bus-m$1" \
    "$build/bench/haul-launch" --config "$team" --scenario "$scenario" --out "$out" \
    --bus "unixbus:load-m$1" --timeout-s 120 >"$work/mission-$1.txt" 2>&1 || true
  if why=$(bash "$source_dir/tests/e2e/check_report.sh" "$out" 0.02 0.02 2>&1); then
    record mission "demo $1" 1 $((SECONDS - start)) ""
  else
    why=$(echo "$why" | grep -m1 FAILED | sed 's/^check_report: FAILED: //')
    local stop
    stop=$(grep -h -m1 -o 'exit [0-9]*: .*' "$out/logs/haul-planner.log" 2>/dev/null | cut -c1-140)
    record mission "demo $1" 0 $((SECONDS - start)) "$why${stop:+ ($stop)}"
  fi
}

run_drill() {  # run_drill NAME ROUND
  local out=$work/drill-$1-$2 start=$SECONDS
  unshare -n bash -c 'ip link set lo up; eval "$netns_setup"; exec "$@"' _ env HAUL_UNIXBUS_DIR="$work/bus-d$2" \
    "$build/bench/haul-drill" --drill "$source_dir/tests/drills/$1.yaml" --out "$out" \
    --json "$out.json" >"$out.txt" 2>&1 || true
  if jq -e '.[0].passed == true' "$out.json" >/dev/null 2>&1; then
    record drill "$1" 1 $((SECONDS - start)) ""
  else
    local why
    why=$(jq -r '.[0].missed | join("; ")' "$out.json" 2>/dev/null || tail -n 1 "$out.txt")
    record drill "$1" 0 $((SECONDS - start)) "$(echo "$why" | cut -c1-200)"
  fi
}

run_secure_starts() {
  local tool=$build/tests/security/haul-secure-start start=$SECONDS
  if [[ ! -x $tool ]]; then
    record secure "starts" 0 0 "no $tool in this build"
    return
  fi
  bash "$source_dir/tests/security/secure_start_test.sh" "$tool" \
    "$source_dir/deploy/security/haul-security" "$team" "$secure" 10 >"$work/secure.txt" 2>&1 || true
  local k
  for k in $(seq "$secure"); do
    local line
    line=$(grep -m1 "^start *$k:" "$work/secure.txt" || echo "start $k: did not run")
    if [[ $line == *"complete in"* ]]; then
      record secure "start $k" 1 "$(echo "$line" | awk '{print $5}')" ""
    else
      record secure "start $k" 0 10 "$(echo "$line" | cut -d: -f2- | cut -c1-200)"
    fi
  done
}

drill_names() {
  if [[ $drills == all ]]; then
    for f in "$source_dir"/tests/drills/*.yaml; do basename "$f" .yaml; done
  else
    echo "${drills//,/ }"
  fi
}

# ---- run ---------------------------------------------------------------------------------------

echo "load_test: $build, files of $source_dir; neighbours $neighbours; $(nproc) cores"
for n in ${neighbours//,/ }; do start_neighbour "$n"; done
sleep 3  # the neighbours get going
load_start=$(cut -d' ' -f1 /proc/loadavg)
for k in $(seq "$missions"); do run_mission "$k"; done
for r in $(seq "$rounds"); do
  for d in $(drill_names); do run_drill "$d" "$r"; done
done
[[ $secure -eq 0 ]] || run_secure_starts
load_end=$(cut -d' ' -f1 /proc/loadavg)

# ---- report ------------------------------------------------------------------------------------

echo
printf '%-8s %-22s %5s %6s %6s %8s\n' work name runs passed rate median_s
cut -f1,2 "$results" | sed -e 's/^mission\t.*/mission\tdemo/' -e 's/^secure\t.*/secure\tstart/' |
  sort -u | while IFS=$'\t' read -r kind name; do
    rows=$(awk -F'\t' -v k="$kind" -v n="$name" \
      '$1 == k && (k == "drill" ? $2 == n : 1) {print $3 "\t" $4}' "$results")
    runs=$(echo "$rows" | wc -l)
    ok=$(echo "$rows" | awk -F'\t' '$1 == 1' | wc -l)
    median=$(echo "$rows" | cut -f2 | sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}')
    printf '%-8s %-22s %5d %6d %5.0f%% %8.1f\n' "$kind" "$name" "$runs" "$ok" \
      "$(awk -v a="$ok" -v b="$runs" 'BEGIN {print 100 * a / b}')" "$median"
  done
total=$(wc -l <"$results")
passed=$(awk -F'\t' '$3 == 1' "$results" | wc -l)
echo "load_test: $passed of $total runs passed beside $neighbours (load average $load_start at the start, $load_end at the end)"
if [[ $passed -lt $total ]]; then
  echo "load_test: failures:"
  awk -F'\t' '$3 == 0 { printf "  %s %s: %s\n", $1, $2, $5 }' "$results"
fi
if [[ -n $json ]]; then
  jq -R -s --arg neighbours "$neighbours" --arg build "$build" \
    'split("\n") | map(select(length > 0) | split("\t")
       | {work: .[0], name: .[1], passed: (.[2] == "1"), seconds: (.[3] | tonumber), why: .[4]})
     | {neighbours: ($neighbours | split(",")), build: $build, runs: .}' "$results" >"$json"
fi
[[ $passed -eq $total ]]
