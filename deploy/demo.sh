#!/usr/bin/env bash
# Installs what is missing, builds haul (Release) and runs the main job.
#
# Until the online planner, agents, bridge and plant simulator land (issue 7), the main job is
# a two-process DDS smoke run of haul's own types on loopback: a planner-side process streams
# RobotCommand to two robots and each agent-side process answers with RobotStatus. Both print
# what they sent and received. Exit status 0 means every robot echoed the last command.
set -euo pipefail
cd "$(dirname "$0")/.."

bash deploy/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
fastdds shm clean >/dev/null 2>&1 || true

smoke=build/release/tests/haul-dds-smoke
profiles=deploy/dds/haul_profiles.xml
"$smoke" --role agent --robot-id 1 --profiles "$profiles" --count 5 &
a1=$!
"$smoke" --role agent --robot-id 2 --profiles "$profiles" --count 5 &
a2=$!
trap 'kill $a1 $a2 2>/dev/null || true' EXIT
status=0
"$smoke" --role planner --robots 1,2 --profiles "$profiles" --count 5 || status=$?
wait "$a1" || status=$?
wait "$a2" || status=$?
trap - EXIT
if [[ $status -eq 0 ]]; then echo "demo: OK"; else echo "demo: FAILED (status $status)"; fi
exit "$status"
