# Sourced by load_test.sh: the neighbours a busy host runs beside haul's timing-sensitive work.
# start_neighbour NAME starts one in a session of its own (its id goes to `sessions`, which
# load_test.sh kills whole at the end: `timeout`, as run_in_vcan.sh uses it, puts its child in a
# process group of its own, so killing the group alone left user-mode Linux running); each runs
# until killed. Uses $build (the missions' binaries),
# $tools (haul-dds-rematch and haul-secure-start: this tree's build), $source_dir and $work.

neighbour_cpu() { stress-ng --cpu 2 --timeout 0 --quiet; }

# Another simulated team's missions, one after another, on a network and a bus of its own.
neighbour_team() {
  local k=0
  while :; do
    k=$((k + 1))
    unshare -n bash -c 'ip link set lo up; exec "$@"' _ env HAUL_UNIXBUS_DIR="$work/bus-neighbour" \
      "$tools/bench/haul-launch" --config "$here/../../sim/scenarios/exp3_team.yaml" \
      --scenario "$here/../../sim/scenarios/exp3_demo.yaml" --out "$work/neighbour-team-$((k % 2))" \
      --bus unixbus:neighbour --timeout-s 120 >/dev/null 2>&1 || true
  done
}

# A user-mode Linux guest that writes CAN frames on its vcan0 without pause.
neighbour_uml() {
  HAUL_VCAN_TIMEOUT_S=100000 bash "$here/../vcan/run_in_vcan.sh" \
    bash -c 'while :; do cansend vcan0 123#0011223344556677; done'
}

# 16 more DDS participants in their own namespace, one of them restarted every 5 s.
neighbour_dds() {
  unshare -n bash -c 'ip link set lo up; exec "$@"' _ "$tools/tests/haul-dds-rematch" \
    --profiles "$here/../../deploy/dds/haul_profiles.xml" --peers 16 --restarts 100000 \
    --restart-delay-s 5 --max-s 60 --limit-s 60
}

# Secure team starts, one after another.
neighbour_security() {
  while :; do
    bash "$here/../security/secure_start_test.sh" "$tools/tests/security/haul-secure-start" \
      "$here/../../deploy/security/haul-security" "$here/../../sim/scenarios/exp3_team.yaml" 1000 10 \
      >/dev/null 2>&1 || true
  done
}

start_neighbour() {
  local need=
  case $1 in
    none) return ;;
    cpu) command -v stress-ng >/dev/null || need="stress-ng (apt-get install stress-ng)" ;;
    uml) command -v cansend >/dev/null || need="cansend (apt-get install can-utils)" ;;
    team) [[ -x $tools/bench/haul-launch ]] || need="$tools/bench/haul-launch" ;;
    dds) [[ -x $tools/tests/haul-dds-rematch ]] || need="$tools/tests/haul-dds-rematch" ;;
    security) [[ -x $tools/tests/security/haul-secure-start ]] || need="$tools/tests/security/haul-secure-start" ;;
  esac
  [[ -z $need ]] || { echo "load_test: neighbour $1 needs $need" >&2; exit 2; }
  export -f "neighbour_$1"
  export build tools source_dir work here
  setsid bash -c 'echo $$ >"$work/session-$1"; exec bash -c "neighbour_$1"' _ "$1" \
    >>"$work/neighbour-$1.log" 2>&1 &
  local k
  for k in $(seq 50); do [[ -s $work/session-$1 ]] && break; sleep 0.1; done
  sessions+=("$(cat "$work/session-$1")")
  echo "load_test: neighbour $1 started (session ${sessions[-1]})"
}
