#!/usr/bin/env bash
# Installs what is missing, builds haul (Release) and runs the main job: four simulated robots
# carry a payload around an obstacle in its way to the goal (the paper's Experiment 3 team and
# mission, goal (3, 0); sim/scenarios/demo_team.yaml),
# through the same processes, DDS topics and CAN frames that drive real robots: haul-sim plays
# the motor controllers and the mocap system, one haul-agent per robot drives its controllers
# over CAN, haul-mocap-bridge decodes the NatNet stream, haul-planner plans and commands.
# haul-launch starts them, stops them all at the end and writes a report (metrics.json,
# paths.svg, latency.svg, logs/); the last line printed says where. About 40 s after the build.
#
# The CAN bus is vcan0 when the host has one, else haul's userspace bus. When this script may
# (root, or user namespaces), the run happens in a private network namespace with only
# loopback up, so no traffic leaves the machine.
#   HAUL_DEMO_OUT=DIR   where the report goes (default: build/demo-report)
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ "${HAUL_DEMO_IN_NETNS:-}" != 1 ]]; then
  bash deploy/install-deps.sh
  cmake --preset release
  cmake --build --preset release -j "$(nproc)"
  fastdds shm clean >/dev/null 2>&1 || true
  if unshare -n true 2>/dev/null; then
    HAUL_DEMO_IN_NETNS=1 exec unshare -n bash "$0" "$@"
  fi
else
  ip link set lo up
fi

out=${HAUL_DEMO_OUT:-build/demo-report}
rm -rf "$out"
build/release/bench/haul-launch --config sim/scenarios/demo_team.yaml \
  --scenario sim/scenarios/exp3_demo.yaml --out "$out"
