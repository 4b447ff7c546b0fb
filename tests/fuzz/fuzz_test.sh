#!/usr/bin/env bash
# Runs a libFuzzer target for a bounded time from a copy of its checked-in seed corpus (the
# checked-in folder is never written). Fails when libFuzzer finds a crash, a sanitizer report, a
# broken check (abort) or a timeout. Prints libFuzzer's final figures.
#   usage: fuzz_test.sh FUZZER SEED_CORPUS SECONDS MAX_LEN
set -euo pipefail
fuzzer=$(realpath "$1")
seeds=$(realpath "$2")
seconds=${3:-20}
max_len=${4:-4096}
name=$(basename "$fuzzer")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/corpus"
cp "$seeds"/* "$work/corpus/"
echo "$name: $(ls "$work/corpus" | wc -l) seeds, ${seconds} s"
cd "$work"
set +e
"$fuzzer" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" >"$work/log" 2>&1
status=$?
set -e
grep -E " cov: " "$work/log" | tail -1 || true  # the last coverage line
grep -E "^Done|^stat::|broken|ERROR|runtime error|SUMMARY" "$work/log" | tail -20 || true
echo "$name: corpus after the run: $(ls "$work/corpus" | wc -l) inputs"
if ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* >/dev/null 2>&1; then
  tail -40 "$work/log"
  for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
    [[ -f $f ]] && { echo "--- $f"; xxd "$f" | head -20; }
  done
  echo "$name: FAILED: the fuzzer found an input that breaks the target"
  exit 1
fi
[[ $status -eq 0 ]] || { tail -40 "$work/log"; echo "$name: FAILED: exit $status"; exit 1; }
echo "$name: PASSED"
