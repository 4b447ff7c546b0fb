#!/usr/bin/env bash
# The robot side under a real systemd: a QEMU guest (tests/vcan/run_in_vcan.sh, HAUL_QEMU_SYSTEMD)
# boots Debian's systemd as PID 1 on the host's root (read-only, under an overlay), with the
# project's build installed as deploy/README.md says (cmake --install, systemd-sysusers, the
# team file in /etc/haul, systemctl enable haul-can@vcan0 haul-agent@1 haul-agent@2). A check
# unit then does what an operator and a failing robot would, while candump records vcan0 and
# `systemctl show` is polled; the host judges from those two records only:
#   1. haul-can@vcan0 brings vcan0 up when it appears (udev, BindsTo= the device);
#   2. haul-agent@1 stays "activating" with no motor controllers, and reaches "active" (READY=1)
#      only after both its controllers' heartbeats say closed-loop control;
#   3. a hung agent (SIGSTOP) is killed by the watchdog (Result=watchdog) and a new one started
#      within WatchdogSec + RestartSec of the last watchdog ping it could have sent;
#   4. a SIGKILLed agent's controllers get zero speed and idle from ExecStopPost= after the kill;
#   5. a crash loop (haul-agent@2 killed each time it is up) ends in start-limit-hit after
#      StartLimitBurst starts;
#   6. the agent ran hardened (User=haul, RestrictAddressFamilies with AF_CAN, no capabilities)
#      and still opened its CAN socket (it reached READY).
# Guest times are the guest's virtual clock (QEMU icount), not the host's.
#   systemd_guest_test.sh BUILD_DIR SOURCE_DIR REPORT_DIR     (on the host; REPORT_DIR is kept)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "systemd_guest_test: FAILED: $*"; exit 1; }

# ---- in the guest, chrooted before systemd starts: install as deploy/README.md says ----
prepare() {
  local build=$1 src=$2 report=$3
  cmake --install "$build" >"$report/install.log" 2>&1 || { cat "$report/install.log"; return 1; }
  systemd-sysusers /usr/local/lib/sysusers.d/haul.conf
  # The Experiment 3 team with every robot on vcan0, the DDS profiles where install put them.
  sed -e 's|interface: unixbus:haul-exp3|interface: vcan0|' \
      -e 's|profiles_file: .*|profiles_file: /etc/haul/dds/haul_profiles.xml|' \
      "$src/sim/scenarios/exp3_team.yaml" >/etc/haul/config/team.yaml
  # This robot's bus is vcan0: the agent's CAN drop-in replaced, as deploy/README.md says.
  mkdir -p /etc/systemd/system/haul-agent@.service.d
  printf '[Unit]\nWants=haul-can@vcan0.service\nAfter=haul-can@vcan0.service\n' \
    >/etc/systemd/system/haul-agent@.service.d/can.conf
  systemctl enable haul-can@vcan0.service haul-agent@1.service haul-agent@2.service
  # The guest boots this host's own root: its /tmp holds the test's tree (a CI clone lives in
  # /tmp), which systemd-tmpfiles' "D /tmp" would empty at boot, so that goes; so do the
  # host's timers and services that have nothing to do with a robot and only cost boot time.
  systemctl mask systemd-tmpfiles-setup.service systemd-tmpfiles-clean.timer \
    apt-daily.timer apt-daily-upgrade.timer dpkg-db-backup.timer e2scrub_all.timer fstrim.timer \
    man-db.timer systemd-timesyncd.service systemd-pstore.service >/dev/null 2>&1 || true
  cat >/etc/systemd/system/haul-hil.target <<EOF
[Unit]
Description=haul hardware-in-the-loop check (systemd_guest_test.sh)
Requires=basic.target haul-hil-check.service
After=basic.target
EOF
  cat >/etc/systemd/system/haul-hil-check.service <<EOF
[Unit]
Description=haul: the robot side's units under systemd, checked
After=basic.target
[Service]
Type=oneshot
ExecStart=/bin/bash $here/systemd_guest_test.sh check $(printf '%q' "$src") $(printf '%q' "$report") $HAUL_VCAN_IO
StandardOutput=append:$HAUL_VCAN_IO/output.txt
StandardError=append:$HAUL_VCAN_IO/output.txt
EOF
}

# ---- in the guest, under systemd: act, and record ----
# Bash builtins only in what repeats: in the guest every exec reads its binary through 9p, and
# a guest waiting for the host's answers skips ahead in virtual time.
now() { echo "$EPOCHREALTIME"; }
pause() { read -r -t "$1" -u "$pause_fd" || true; }  # sleep without a process
# The actions, also straight into the shared report (progress, and what a hung run did).
event() {
  echo "$EPOCHREALTIME $*" >>"$rec/events.txt"
  echo "$EPOCHREALTIME $*" >>"$report_dir/progress.txt"
}
# One `systemctl show` of UNIT, recorded in show.txt ("T UNIT Prop=value ..."); sets the
# globals active, pid and result. Every wait below polls through it, each 50 ms: a systemctl
# call costs the guest's one CPU some ms, so nothing polls in the background.
sample() {
  local line
  line=$(systemctl show -p ActiveState,SubState,MainPID,Result,NRestarts,WatchdogTimestampMonotonic \
    -p ExecMainStartTimestampMonotonic,ExecMainExitTimestampMonotonic \
    -p StateChangeTimestampMonotonic "$1")
  line=${line//$'\n'/ }
  echo "$EPOCHREALTIME $1 $line" >>"$rec/show.txt"
  [[ $line =~ ActiveState=([a-z-]+) ]] && active=${BASH_REMATCH[1]}
  [[ $line =~ MainPID=([0-9]+) ]] && pid=${BASH_REMATCH[1]}
  [[ $line =~ Result=([a-z-]+) ]] && result=${BASH_REMATCH[1]}
}
wait_for() {  # wait_for UNIT ACTIVE_STATE SECONDS
  local deadline
  deadline=$((EPOCHSECONDS + $3))
  while ((EPOCHSECONDS <= deadline)); do
    sample "$1"
    [[ $active == "$2" ]] && return 0
    pause 0.05
  done
  event "timeout waiting for $1 to be $2"
  return 1
}
wait_new_pid() {  # wait_new_pid UNIT OLD_PID SECONDS: until a new main process is active
  local deadline
  deadline=$((EPOCHSECONDS + $3))
  while ((EPOCHSECONDS <= deadline)); do
    sample "$1"
    [[ $pid != 0 && $pid != "$2" && $active == active ]] && return 0
    pause 0.05
  done
  event "timeout waiting for a new $1"
  return 1
}

check_units() {
  local src=$1
  ip link add dev vcan0 type vcan
  event "vcan0 added"
  wait_for haul-can@vcan0 active 20 || true
  candump -L vcan0 >"$rec/frames.log" &
  bg_pids+=($!)
  sleep 0.2
  event "start haul-agent@1 without controllers"
  systemctl start --no-block haul-agent@1
  local until=$((${EPOCHREALTIME/./} + 1500000))  # 1.5 s: its state while no controller answers
  while ((${EPOCHREALTIME/./} < until)); do
    sample haul-agent@1
    pause 0.1
  done
  event "start haul-sim"
  haul-sim --config /etc/haul/config/team.yaml --scenario "$src/sim/scenarios/exp3_demo.yaml" \
    --bus socketcan:vcan0 >"$rec/sim.txt" 2>&1 &
  bg_pids+=($!)
  wait_for haul-agent@1 active 10 || true
  # The start-up's failed attempts (no controllers yet) count toward the start limit; an
  # operator's reset-failed clears that, so the steps below start from a clean count.
  systemctl reset-failed haul-agent@1
  pause 1
  sample haul-agent@1
  local old=$pid
  event "SIGSTOP haul-agent@1 pid $old"
  kill -STOP "$old"
  wait_new_pid haul-agent@1 "$old" 10 || true
  pause 1
  sample haul-agent@1
  old=$pid
  event "SIGKILL haul-agent@1 pid $old"
  kill -KILL "$old"
  wait_new_pid haul-agent@1 "$old" 10 || true
  crash_loop
  sleep 0.5
  systemctl show haul-agent@1 >"$rec/agent1-show.txt"
  systemctl show haul-agent@2 >"$rec/agent2-show.txt"
  systemctl show haul-can@vcan0 >"$rec/can-show.txt"
  ip -details link show vcan0 >"$rec/vcan0.txt"
}

# haul-agent@2 killed each time it is up, until systemd stops restarting it; then 3 s more
# (three RestartSec) in which no new one may start.
crash_loop() {
  local k old
  event "start haul-agent@2"
  systemctl start haul-agent@2 || true
  for ((k = 1; k <= 8; ++k)); do
    sample haul-agent@2
    [[ $active == active ]] || break
    old=$pid
    event "SIGKILL haul-agent@2 pid $old (crash $k)"
    kill -KILL "$old"
    wait_new_pid haul-agent@2 "$old" 4 || break
  done
  for ((k = 0; k < 30; ++k)); do
    sample haul-agent@2
    pause 0.1
  done
  event "crash loop over"
}

check() {
  local src=$1 report=$2 io=$3
  # However the check ends: its status for the host, then power off.
  trap "echo \$? >$(printf '%q' "$io")/status; sync; echo o >/proc/sysrq-trigger" EXIT
  report_dir=$report
  exec {pause_fd}<> <(:)
  rec=$(mktemp -d /tmp/haul-systemd.XXXXXX)
  bg_pids=()
  event "guest up: $(uname -r), $(systemctl --version | head -n 1)"
  check_units "$src" || event "check_units failed: $?"
  kill "${bg_pids[@]}" 2>/dev/null || true
  systemctl stop haul-agent@1 haul-agent@2 || true
  journalctl --no-pager -o short-monotonic -u 'haul-*' >"$rec/journal.txt" 2>&1 || true
  cp -a "$rec/." "$report/"
}

case ${1:-} in
  prepare) shift; prepare "$@"; exit ;;
  check) shift; check "$@"; exit ;;
esac

# ---- on the host ----
[[ $# -eq 3 ]] || { echo "usage: systemd_guest_test.sh BUILD_DIR SOURCE_DIR REPORT_DIR" >&2; exit 2; }
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) report=$3
rm -rf "$report"
mkdir -p "$report"
report=$(cd "$report" && pwd)
HAUL_VCAN_WAYS=qemu HAUL_QEMU_SYSTEMD=1 HAUL_VCAN_SHARE=$report \
  HAUL_QEMU_APPEND="systemd.unit=haul-hil.target ${HAUL_SYSTEMD_APPEND:-systemd.show_status=0}" \
  HAUL_VCAN_TIMEOUT_S=${HAUL_VCAN_TIMEOUT_S:-800} \
  bash "$here/../vcan/run_in_vcan.sh" bash "$0" prepare "$build" "$src" "$report" ||
  fail "the guest run failed (status $?); records in $report"
python3 "$here/systemd_guest_judge.py" "$report" "$src/deploy/systemd/haul-agent@.service"
