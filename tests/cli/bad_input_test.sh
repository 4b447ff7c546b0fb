#!/usr/bin/env bash
# Issue 19: bad values from a command line or a file are refused at once, naming the flag or key
# and the value, with exit status 2; nothing hangs (every case is bounded by `timeout`), nothing
# reaches a bus. Each case is one defect the bad-input probe found (D1, D5, D6, D8, messages).
#   usage: bad_input_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
team=$src/sim/scenarios/exp3_team.yaml
plant=$src/sim/scenarios/exp3_demo.yaml
failed=0
cases=0

# expect STATUS "TEXT" COMMAND...: the command ends within 20 s with STATUS and prints TEXT.
expect() {
  local want=$1 text=$2
  shift 2
  cases=$((cases + 1))
  local out status
  out=$(cd "$work" && timeout 20 "$@" 2>&1 </dev/null)
  status=$?
  if [[ $status -ne $want ]] || [[ $out != *"$text"* ]]; then
    echo "FAIL: $*"
    echo "  expected exit $want and: $text"
    echo "  got exit $status and: $(echo "$out" | head -5)"
    failed=$((failed + 1))
  else
    echo "ok: exit $status: $(echo "$out" | grep -F -m1 -- "$text")"
  fi
}

# A team file like exp3_team.yaml, edited by the sed script EDIT, which must change it.
variant() {
  local name=$1 edit=$2
  sed -e "$edit" -e "s|profiles_file: .*|profiles_file: $src/deploy/dds/haul_profiles.xml|" \
    "$team" >"$work/$name"
  ! diff -q <(sed "s|profiles_file: .*||" "$team") <(sed "s|profiles_file: .*||" "$work/$name") \
    >/dev/null || { echo "variant $name: '$edit' changed nothing"; exit 1; }
}

# D1: gear_ratio 1e39 put +-inf on the bus in the dry run.
variant gear.yaml "0,/^    wheel_radius_m: 0.033\$/s//    wheel_radius_m: 0.033\n    gear_ratio: 1e39/"
expect 2 "gear_ratio: expected 0.01..1000 (motor turns per wheel turn), got 1e+39" \
  "$bin/robot_agent/haul-agent" --config "$work/gear.yaml" --robot 1 --dry-run --twist 0.1,0
# D6: a planner rate of 1e-20 Hz overflowed its clock and --max-duration-s.
variant rate.yaml "s/^  control_rate_hz: 50\$/  control_rate_hz: 1e-20/"
expect 2 "planner.control_rate_hz: expected 0.1..1000 Hz, got 1e-20" \
  "$bin/planner/haul-planner" --config "$work/rate.yaml" --max-duration-s 1
# D5: offline missions that never end or crash.
printf 'start: [0, 0, 0]\ngoal: [3, 0, 0]\nsteps: 10\npreset: paper-table\nformation: [{x_m: 0.3, y_m: 0.3}]\nsim: {dt_s: 1e-12}\n' >"$work/dt.yaml"
expect 2 "sim.dt_s: expected 0.0001..1 s, got 1e-12" \
  "$bin/bench/haul-bench" run --scenario "$work/dt.yaml" --quiet
sed 's|sim: {dt_s: 1e-12}|obstacles: [{x_m: 1e308, y_m: 0}]|' "$work/dt.yaml" >"$work/far.yaml"
expect 2 "obstacles[0].x_m: expected -1000..1000 m, got 1e+308" \
  "$bin/bench/haul-bench" run --scenario "$work/far.yaml" --quiet
expect 2 "--steps: expected a whole number in 1..10000 steps, got '100000000'" \
  "$bin/bench/haul-bench" run --scenario "$src/bench/scenarios/exp1_paper_sim.yaml" \
  --steps 100000000 --quiet
expect 2 "--robots: expected 1..256 robots, got 1e+06" \
  "$bin/bench/haul-bench" scalability --robots 1000000 --quiet
# D8: exit 1 for bad values, the wrong binaries, wrapped numbers, floods and endless runs.
expect 2 "--bus: expected socketcan:IFACE or unixbus:NAME, got 'bogus:x'" \
  "$bin/sim/haul-sim" --config "$team" --scenario "$plant" --bus bogus:x --duration-s 1
expect 2 "--natnet-address: expected an IPv4 address (a.b.c.d), got '999.0.0.1'" \
  "$bin/sim/haul-sim" --config "$team" --scenario "$plant" --bus unixbus:t19 \
  --natnet-address 999.0.0.1 --duration-s 1
expect 2 "--source: natnet:unicast:HOST: expected an IPv4 address (a.b.c.d), got '999.1.1.1'" \
  "$bin/mocap_bridge/haul-mocap-bridge" --config "$team" --source natnet:unicast:999.1.1.1
expect 2 "--natnet-version: natnet version: expected auto or 3.x / 4.x" \
  "$bin/mocap_bridge/haul-mocap-bridge" --decode --source pcap:/nonexistent --natnet-version 9.9
expect 2 "--methods: unknown method 'magic'" \
  "$bin/bench/haul-bench" scalability --methods fg,magic --quiet
expect 2 "--bus: expected auto, socketcan:IFACE or unixbus:NAME, got 'bogus:x'" \
  "$bin/bench/haul-launch" --config "$team" --scenario "$plant" --out "$work/o" --bus bogus:x
expect 2 "--bin-dir: '/nonexistent' is not a directory" \
  "$bin/bench/haul-launch" --config "$team" --scenario "$plant" --out "$work/o" \
  --bin-dir /nonexistent
expect 2 "--robot: expected a whole number in 1..65535, got '4294967297'" \
  "$bin/bench/haul-drill-rogue" --config "$team" --robot 4294967297
expect 2 "--rate-hz: expected a number in 0.1..10000 Hz, got '1e-300'" \
  "$bin/bench/haul-drill-rogue" --config "$team" --robot 1 --rate-hz 1e-300
expect 2 "--duration-s: expected a number in 0.001..86400 s, got 'inf'" \
  "$bin/bench/haul-drill-rogue" --config "$team" --robot 1 --duration-s inf
# Messages: a directory and CR-only line ends are not "empty".
expect 2 "$work: is a directory, expected a YAML file" \
  "$bin/robot_agent/haul-agent" --config "$work" --robot 1 --dry-run --twist 0,0
tr '\n' '\r' <"$team" >"$work/cr.yaml"
expect 2 "has line ends that are a carriage return alone" \
  "$bin/robot_agent/haul-agent" --config "$work/cr.yaml" --robot 1 --dry-run --twist 0,0

echo "bad_input_test: $cases cases, $((cases - failed)) refused as expected"
[[ $failed -eq 0 ]] || { echo "bad_input_test: FAILED"; exit 1; }
echo "bad_input_test: PASSED"
