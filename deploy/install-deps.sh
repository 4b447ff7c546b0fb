#!/usr/bin/env bash
# Installs, with apt, whatever haul needs to build, test and run that is not installed yet.
# Idempotent: when everything is there it changes nothing and needs no network. Runs as root,
# or through sudo.
set -euo pipefail

packages=(
  build-essential cmake g++ pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libceres-dev libsuitesparse-dev libeigen3-dev
  libyaml-cpp-dev libnlopt-cxx-dev libgtest-dev
  can-utils iproute2 util-linux procps jq python3 tmux
  cyclonedds-dev cyclonedds-tools
  user-mode-linux kmod libsystemd-dev libpcap-dev clang libclang-rt-14-dev
  openssl libssl-dev systemd stress-ng
  qemu-system-x86 busybox-static udev  # hardware-in-the-loop guests (tests/vcan/README.md)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

as_root=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  as_root=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends \
  "${missing[@]}"
