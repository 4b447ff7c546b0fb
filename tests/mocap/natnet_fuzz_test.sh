#!/usr/bin/env bash
# Runs the NatNet decoder fuzzer for a bounded time from a seed corpus of valid packets (3.x,
# 4.0 and 4.1 frames, MODELDEF and SERVERINFO written by haul-mocap-make-capture). Fails when
# libFuzzer finds a crash, a sanitizer report or a broken round trip.
#   usage: natnet_fuzz_test.sh FUZZER MAKE_CAPTURE SECONDS
set -euo pipefail
fuzzer=$1
make_capture=$2
seconds=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/corpus"
"$make_capture" --fuzz-seeds "$work/corpus"
echo "natnet_fuzz_test: $(ls "$work/corpus" | wc -l) seeds, ${seconds} s"
cd "$work"
"$fuzzer" -max_total_time="$seconds" -max_len=4096 -print_final_stats=1 -artifact_prefix="$work/" \
  "$work/corpus" 2>&1 | tail -25
status=${PIPESTATUS[0]}
if ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* >/dev/null 2>&1; then
  for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-*; do
    [[ -f $f ]] && { echo "--- $f"; xxd "$f" | head -20; }
  done
  echo "natnet_fuzz_test: FAILED: the fuzzer found an input that breaks the decoder"
  exit 1
fi
[[ $status -eq 0 ]] || { echo "natnet_fuzz_test: FAILED: fuzzer exited with $status"; exit 1; }
echo "natnet_fuzz_test: PASSED"
