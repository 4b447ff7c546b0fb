#!/usr/bin/env bash
# run_in_vcan.sh CMD ARGS...: runs CMD where a SocketCAN interface vcan0 is up, and exits with
# CMD's status. For hardware-in-the-loop tests and drills that need a real kernel CAN stack.
# The ways, tried in the order HAUL_VCAN_WAYS gives (default host,netns,qemu,uml):
#   host   the host already has vcan0 up and AF_CAN works: CMD runs directly.
#   netns  the host can make one (root, vcan module): CMD runs in a private network namespace
#          (unshare -n) with vcan0 and loopback up, so the host's interfaces are left alone.
#   qemu   a kernel without CAN (this CI container): CMD runs in a QEMU guest in instruction
#          counting mode (virtual time: host load stretches wall time, not what the guest sees),
#          one CPU, 2 GiB, Debian's own kernel (qemu_kit.sh, cached in HAUL_QEMU_KIT), the
#          host's root read-only under a tmpfs overlay, so the guest changes no host file
#          except in HAUL_VCAN_SHARE (a folder shared read-write, for reports).
#   uml    Debian's user-mode Linux (/usr/bin/linux.uml) booted read-write on the host's
#          filesystem (hostfs), can, can-raw, can-dev and vcan from /usr/lib/uml/modules.
#          About 5 s a boot against QEMU's 10, but every system call costs 60x: for light
#          component tests only.
#   In a guest: vcan0 (txqueuelen 1000) and lo up, a tmpfs on /dev/shm (Fast DDS's shared
#   memory), HOME, the working directory and every HAUL_* variable carried over; CMD's status
#   and output come back through files. One boot per call: run several checks per CMD.
#   If none of the ways works the script FAILS (exit 1); it never skips.
#
# Environment:
#   HAUL_VCAN_TIMEOUT_S  bound on the whole run, boot included (default 120); exit 124 on expiry
#   HAUL_VCAN_WAYS       the ways to try, in order (comma-separated)
#   HAUL_VCAN_MODE       one way only (host, netns, qemu or uml; auto = HAUL_VCAN_WAYS)
#   HAUL_QEMU_KIT        where qemu_kit.sh caches the kernel and initramfs (ctest: the build
#                        tree's vcan-qemu/; default ~/.cache/haul-vcan-qemu)
#   HAUL_QEMU, HAUL_UML  the emulators (qemu-system-x86_64, /usr/bin/linux.uml)
#   HAUL_VCAN_SHARE      a host folder the QEMU guest may write (at the same path)
#   HAUL_QEMU_SYSTEMD=1  QEMU boots systemd as PID 1; CMD then runs before it, chrooted, to
#                        install units (tests/deploy/systemd_guest_test.sh)
#   In the guest HAUL_VCAN_GUEST=uml or qemu tells timing checks where they run.
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: run_in_vcan.sh CMD ARGS..." >&2
  exit 2
fi
timeout_s=${HAUL_VCAN_TIMEOUT_S:-120}
mode=${HAUL_VCAN_MODE:-auto}
ways=${HAUL_VCAN_WAYS:-host,netns,qemu,uml}
[[ $mode == auto ]] || ways=$mode
uml=${HAUL_UML:-/usr/bin/linux.uml}
qemu=${HAUL_QEMU:-qemu-system-x86_64}
qemu_kit=${HAUL_QEMU_KIT:-${XDG_CACHE_HOME:-${HOME:-/root}/.cache}/haul-vcan-qemu}
here=$(cd "$(dirname "$0")" && pwd)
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

# The head of every guest script: bash, PATH, HOME, HAUL_VCAN_GUEST=$1 (for timing checks: they
# run on one virtual CPU) and the caller's HAUL_* settings.
write_env_header() {
  echo '#!/bin/bash'
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
  echo "export HOME=$(printf '%q' "${HOME:-/root}")"
  echo "export HAUL_VCAN_GUEST=$1"
  while IFS='=' read -r name _; do
    [[ "$name" == HAUL_* && "$name" != HAUL_VCAN_GUEST ]] &&
      echo "export $name=$(printf '%q' "${!name}")"
  done < <(env)
}

# The guest's script: the caller's environment, a tmpfs on /dev/shm, vcan0 and lo up, then CMD
# with its output and status in DIR. $1: uml or qemu.
write_guest_script() {
  local guest=$1 dir=$2
  shift 2
  local cmd
  cmd=$(printf '%q ' "$@")
  {
    write_env_header "$guest"
    echo "out=$dir/output.txt"
    echo "guest=$guest"
    cat <<'GUEST'
{
  mountpoint -q /proc || mount -t proc proc /proc
  mountpoint -q /sys || mount -t sysfs sys /sys
  mkdir -p /dev/shm /dev/pts
  mountpoint -q /dev/pts || mount -t devpts devpts /dev/pts
  mount -t tmpfs -o size=256m tmpfs /dev/shm
  if [[ $guest == uml ]]; then
    m=/usr/lib/uml/modules/$(uname -r)/kernel
    for ko in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko \
              drivers/net/can/vcan.ko; do
      insmod "$m/$ko" || echo "run_in_vcan (guest): insmod $ko failed"
    done
  fi
  ip link set lo up
  ip link add dev vcan0 type vcan && ip link set vcan0 txqueuelen 1000 && ip link set vcan0 up
  echo "run_in_vcan (guest): $guest, kernel $(uname -r), $(ip -br link show vcan0)"
} >"$out" 2>&1
GUEST
    echo "cd $(printf '%q' "$PWD")"
    echo "$cmd >>\"\$out\" 2>&1"
    echo "echo \$? >$dir/status"
    echo 'sync'
    if [[ $guest == qemu ]]; then
      echo 'echo o >/proc/sysrq-trigger; sleep 10'
    else
      echo 'poweroff -f'
    fi
  } >"$dir/init.sh"
  chmod +x "$dir/init.sh"
}

# HAUL_QEMU_SYSTEMD's script: CMD, chrooted before systemd starts (it installs the units that
# then write DIR/status); when CMD fails, its status and a power-off instead.
write_prepare_script() {
  local dir=$1
  shift
  {
    write_env_header qemu
    echo "export HAUL_VCAN_IO=$dir"
    echo "cd $(printf '%q' "$PWD")"
    echo "$(printf '%q ' "$@") >>$dir/output.txt 2>&1 && exit 0"
    echo "echo \$? >$dir/status; sync; echo o >/proc/sysrq-trigger; sleep 10"
  } >"$dir/init.sh"
  chmod +x "$dir/init.sh"
}

# After a guest: prints its output and returns CMD's status (99 when it left none).
guest_result() {
  local dir=$1 rc=$2
  [[ -f "$dir/output.txt" ]] && cat "$dir/output.txt"
  if [[ ! -s "$dir/status" ]]; then
    say "FAILED: the guest left no exit status (exit $rc; 124 means timeout); console tail:"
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

run_uml() {
  [[ -x "$uml" ]] || { say "no user-mode Linux at $uml (apt-get install user-mode-linux)"; return 98; }
  local dir
  dir=$(mktemp -d /tmp/haul-vcan-XXXXXX)
  write_guest_script uml "$dir" "$@"
  say "no vcan on this host: booting user-mode Linux (bounded by ${timeout_s} s)"
  local rc=0
  TMPDIR=/dev/shm timeout -k 5 "$timeout_s" "$uml" mem=1G root=/dev/root rootfstype=hostfs \
    rootflags=/ rw "init=$dir/init.sh" con=null con0=fd:0,fd:1 </dev/null \
    >"$dir/console.txt" 2>&1 || rc=$?
  guest_result "$dir" "$rc"
}

# QEMU, instruction counting (../shared/hil/README.md): virtual time, one CPU, Debian's kernel
# from qemu_kit.sh, the host's root read-only under an overlay; DIR (and HAUL_VCAN_SHARE) rw.
# HAUL_QEMU_SYSTEMD=1 boots systemd as PID 1 instead of running CMD (then CMD is the prepare
# script that installs the units, and the units write DIR/status; see tests/deploy).
run_qemu() {
  if [[ $qemu != qemu-system-x86_64 && ! -x $qemu ]]; then
    say "no QEMU at $qemu"
    return 98
  fi
  bash "$here/qemu_kit.sh" "$qemu_kit" || return 98
  local dir
  dir=$(mktemp -d /tmp/haul-vcan-XXXXXX)
  local append="console=ttyS0 tsc=reliable quiet haul.io=$dir"
  local share=()
  if [[ -n ${HAUL_VCAN_SHARE:-} ]]; then
    append+=" haul.share=$HAUL_VCAN_SHARE"
    share=(-virtfs "local,path=$HAUL_VCAN_SHARE,mount_tag=haulshare,security_model=passthrough,id=s")
  fi
  if [[ ${HAUL_QEMU_SYSTEMD:-0} == 1 ]]; then
    write_prepare_script "$dir" "$@"
    append+=" haul.prepare=$dir/init.sh haul.run=/lib/systemd/systemd ${HAUL_QEMU_APPEND:-}"
  else
    write_guest_script qemu "$dir" "$@"
    append+=" haul.run=$dir/init.sh"
  fi
  say "no vcan on this host: booting QEMU (icount, kernel $(cat "$qemu_kit/kernel-version")," \
      "bounded by ${timeout_s} s)"
  local rc=0
  timeout -k 5 "$timeout_s" "$qemu" -nodefaults -nographic -no-reboot -accel tcg \
    -icount shift=0,sleep=off -smp 1 -cpu max -m 2G -kernel "$qemu_kit/vmlinux" \
    -initrd "$qemu_kit/initramfs.cpio" -append "$append" \
    -virtfs local,path=/,mount_tag=hostroot,security_model=passthrough,id=r,multidevs=remap,readonly=on \
    -virtfs "local,path=$dir,mount_tag=haulio,security_model=passthrough,id=io" "${share[@]}" \
    -device virtio-rng-pci -nic none -monitor none -serial "file:$dir/console.txt" </dev/null \
    >"$dir/qemu.txt" 2>&1 || rc=$?
  [[ $rc -ne 0 && $rc -ne 124 ]] && cat "$dir/qemu.txt" >&2
  guest_result "$dir" "$rc"
}

try_host() {
  host_has_vcan || return 98
  say "using the host's vcan0"
  timeout -k 5 "$timeout_s" "$@"
}

try_netns() {
  [[ "$(id -u)" == 0 ]] && unshare -n true 2>/dev/null || return 98
  export -f netns_body
  local status=0
  timeout -k 5 "$timeout_s" unshare -n bash -c 'netns_body "$@"' netns_body "$@" || status=$?
  if [[ $status -eq 97 ]]; then
    say "this kernel cannot make a vcan interface"
    return 98
  fi
  say "ran in a private network namespace with vcan0"
  return $status
}

IFS=, read -r -a way_list <<<"$ways"
for way in "${way_list[@]}"; do
  case "$way" in
    host|netns|qemu|uml) ;;
    *) say "HAUL_VCAN_WAYS/HAUL_VCAN_MODE: expected host, netns, qemu or uml, got '$way'"
       exit 2 ;;
  esac
done
for way in "${way_list[@]}"; do
  status=0
  case "$way" in
    host) try_host "$@" || status=$? ;;
    netns) try_netns "$@" || status=$? ;;
    qemu) run_qemu "$@" || status=$? ;;
    uml) run_uml "$@" || status=$? ;;
  esac
  # 98: this way is not to be had here, try the next; 99: its guest never reported.
  [[ $status -eq 99 ]] && { say "FAILED: the $way guest broke down"; exit 1; }
  [[ $status -eq 98 ]] || exit $status
done
say "FAILED: no way to a vcan0 here (tried $ways)"
exit 1
