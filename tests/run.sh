#!/usr/bin/env bash
# Installs what is missing, builds haul (Release, warnings as errors) and runs the whole test
# suite with ctest. Exit status is ctest's. Works on a fresh Debian 12 as root or with sudo.
#   HAUL_JOBS=N  parallel build and test jobs (default: number of cores)
set -euo pipefail
cd "$(dirname "$0")/.."

bash deploy/install-deps.sh
jobs=${HAUL_JOBS:-$(nproc)}

# Stale Fast DDS shared-memory files from a crashed run break later runs.
fastdds shm clean >/dev/null 2>&1 || true

cmake --preset ci
cmake --build --preset ci -j "$jobs"
ctest --preset ci -j "$jobs" --timeout 600
