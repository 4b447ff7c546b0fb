#!/usr/bin/env bash
# A restarted participant is heard again by every long-lived one, and hears them, within 1 s,
# every time: haul-dds-rematch (tests/dds_rematch/main.cc) with 8 peers (the simulated team's
# planner, four agents, bridge, launcher and drill observer), one of them SIGKILLed and restarted
# 1 s later (systemd's RestartSec=1), 20 times, on each participant profile a single host uses:
#   haul_participant           (the default: multicast discovery, here on the loopback)
#   haul_participant_loopback  (unicast discovery to 127.0.0.1 only)
# Timed from the restarted participant being up (its process start-up beside). Inside a
# private network namespace when it may.
#   usage: dds_rematch_test.sh HAUL_DDS_REMATCH PROFILES_XML [RESTARTS]
set -euo pipefail
rematch=$1 profiles=$2 restarts=${3:-20}

source "$(dirname "$0")/lib/private_netns.sh"
haul_private_netns dds_rematch_test "$@"

domain=$((RANDOM % 200 + 1))  # a domain of its own: concurrent runs do not cross-talk
status=0
# The victim differs per profile: its participant id (and so its ports) differs too.
for run in "haul_participant 0" "haul_participant_loopback 5"; do
  read -r profile victim <<<"$run"
  echo "--- $profile, victim peer-$victim"
  "$rematch" --profiles "$profiles" --participant-profile "$profile" --domain "$domain" \
    --peers 8 --victim "$victim" --restarts "$restarts" --max-s 1 || status=1
done
[[ $status == 0 ]] || { echo "dds_rematch_test: FAILED: a restart was heard late (above)"; exit 1; }
echo "dds_rematch_test: PASSED"
