#!/usr/bin/env bash
# run_in_vcan.sh CMD ARGS...: runs CMD where a SocketCAN interface vcan0 is up, and exits with
# CMD's status. For hardware-in-the-loop tests and drills that need a real kernel CAN stack.
#
#   1. The host already has vcan0 up and AF_CAN works: CMD runs directly.
#   2. The host can make one (root, vcan module): CMD runs in a private network namespace
#      (unshare -n) with vcan0 and loopback up, so the host's interfaces are left alone.
#   3. Otherwise (a kernel without CAN, like a CI container): CMD runs inside Debian's
#      user-mode Linux (/usr/bin/linux.uml, package user-mode-linux) booted on the host's
#      filesystem (hostfs, read-write), with can, can-raw, can-dev and vcan loaded from
#      /usr/lib/uml/modules/$(uname -r), vcan0 and lo up, a tmpfs on /dev/shm (Fast DDS's
#      shared memory) and HOME set. One boot per call: run several checks per CMD. The guest
#      has one CPU and 1 GiB; its exit status cannot come back, so CMD's status and output go
#      through files in a temporary folder.
#   If none of these works the script FAILS (exit 1); it never skips.
#
# Environment:
#   HAUL_VCAN_TIMEOUT_S  bound on the whole run, boot included (default 120); exit 124 on expiry
#   HAUL_VCAN_MODE       auto (default), host, netns or uml: force one way (for testing this)
#   Variables named HAUL_* and the working directory are passed into the guest, where
#   HAUL_VCAN_GUEST=uml tells timing checks that they run in user-mode Linux.
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: run_in_vcan.sh CMD ARGS..." >&2
  exit 2
fi
timeout_s=${HAUL_VCAN_TIMEOUT_S:-120}
mode=${HAUL_VCAN_MODE:-auto}
uml=${HAUL_UML:-/usr/bin/linux.uml}
say() { echo "run_in_vcan: $*" >&2; }

host_has_vcan() {
  ip link show vcan0 2>/dev/null | grep -q "state UP\|,UP" &&
    python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)' \
      2>/dev/null
}

# In a fresh network namespace: make vcan0, then run CMD.
netns_body() {
  ip link set lo up
  ip link add dev vcan0 type vcan 2>/dev/null || return 97
  ip link set vcan0 txqueuelen 1000
  ip link set vcan0 up
  "$@"
}

run_uml() {
  [[ -x "$uml" ]] || { say "no user-mode Linux at $uml (apt-get install user-mode-linux)"; return 98; }
  local dir
  dir=$(mktemp -d /tmp/haul-vcan-XXXXXX)
  local cmd
  cmd=$(printf '%q ' "$@")
  {
    echo '#!/bin/bash'
    echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
    echo "export HOME=$(printf '%q' "${HOME:-/root}")"
    echo 'export HAUL_VCAN_GUEST=uml  # for timing checks: they run on one slow virtual CPU'
    # The caller's HAUL_* settings.
    while IFS='=' read -r name _; do
      [[ "$name" == HAUL_* ]] && echo "export $name=$(printf '%q' "${!name}")"
    done < <(env)
    cat <<'GUEST'
out=__DIR__/output.txt
{
  mount -t proc proc /proc
  mount -t sysfs sys /sys
  mkdir -p /dev/shm
  mount -t tmpfs -o size=256m tmpfs /dev/shm
  m=/usr/lib/uml/modules/$(uname -r)/kernel
  for ko in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko \
            drivers/net/can/vcan.ko; do
    insmod "$m/$ko" || echo "run_in_vcan (guest): insmod $ko failed"
  done
  ip link set lo up
  ip link add dev vcan0 type vcan && ip link set vcan0 txqueuelen 1000 && ip link set vcan0 up
  echo "run_in_vcan (guest): kernel $(uname -r), $(ip -br link show vcan0)"
} >"$out" 2>&1
GUEST
    echo "cd $(printf '%q' "$PWD")"
    echo "$cmd >>\"\$out\" 2>&1"
    echo 'echo $? >__DIR__/status'
    echo 'sync'
    echo 'poweroff -f'
  } | sed "s|__DIR__|$dir|g" >"$dir/init.sh"
  chmod +x "$dir/init.sh"
  say "no vcan on this host: booting user-mode Linux (bounded by ${timeout_s} s)"
  local rc=0
  TMPDIR=/dev/shm timeout -k 5 "$timeout_s" "$uml" mem=1G root=/dev/root rootfstype=hostfs \
    rootflags=/ rw "init=$dir/init.sh" con=null con0=fd:0,fd:1 </dev/null \
    >"$dir/console.txt" 2>&1 || rc=$?
  [[ -f "$dir/output.txt" ]] && cat "$dir/output.txt"
  if [[ ! -s "$dir/status" ]]; then
    say "FAILED: the guest left no exit status (uml exit $rc; 124 means timeout); console tail:"
    tail -n 20 "$dir/console.txt" >&2 || true
    rm -rf "$dir"
    [[ $rc -eq 124 ]] && return 124
    return 99
  fi
  local status
  status=$(cat "$dir/status")
  rm -rf "$dir"
  return "$status"
}

status=0
case "$mode" in
  auto|host)
    if host_has_vcan; then
      say "using the host's vcan0"
      timeout -k 5 "$timeout_s" "$@" || status=$?
      exit $status
    fi
    [[ "$mode" == host ]] && { say "FAILED: the host has no vcan0 up"; exit 1; }
    ;;&
  auto|netns)
    if [[ "$(id -u)" == 0 ]] && unshare -n true 2>/dev/null; then
      export -f netns_body
      timeout -k 5 "$timeout_s" unshare -n bash -c 'netns_body "$@"' netns_body "$@" || status=$?
      if [[ $status -ne 97 ]]; then
        say "ran in a private network namespace with vcan0"
        exit $status
      fi
      status=0
      say "this kernel cannot make a vcan interface"
    fi
    [[ "$mode" == netns ]] && { say "FAILED: cannot create vcan0 in a network namespace"; exit 1; }
    ;;&
  auto|uml)
    run_uml "$@" || status=$?
    if [[ $status -ge 98 && $status -le 99 ]]; then
      say "FAILED: neither the host nor user-mode Linux gives a vcan0"
      exit 1
    fi
    exit $status
    ;;
  *)
    say "HAUL_VCAN_MODE must be auto, host, netns or uml, got '$mode'"
    exit 2
    ;;
esac
