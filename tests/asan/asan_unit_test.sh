#!/usr/bin/env bash
# Builds the unit tests with AddressSanitizer and UBSan (the `asan` preset of CMakePresets.json,
# build/asan) and runs them. Any sanitizer report fails the test: UBSan is built with
# -fno-sanitize-recover and ASan aborts on its first error.
#
# One suppression, set by the preset's test environment and nowhere else:
#   ASAN_OPTIONS=new_delete_type_mismatch=0
# Fast DDS 2.9.1 (Debian 12) deletes its StatisticsReaderImpl through a base pointer of another
# size when a DDS reader is deleted, which ASan reports as new-delete-type-mismatch inside
# libfastrtps, not in haul's code; every ASan haul process that deletes a reader needs it
# (without it idl_topics_test stops at "new-delete-type-mismatch ... StatisticsReaderImpl").
#   usage: asan_unit_test.sh SOURCE_DIR [JOBS]
set -euo pipefail
cd "$1"
jobs=${2:-2}
start=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cmake --preset asan >/dev/null
if ! cmake --build --preset asan -j "$jobs" >"$log" 2>&1; then
  grep -E "error" "$log" | head -40
  echo "asan_unit_test: FAILED: the asan build failed"
  exit 1
fi
echo "asan_unit_test: built in $(( $(date +%s) - start )) s"
ctest --preset asan -j "$jobs" --timeout 300
echo "asan_unit_test: PASSED in $(( $(date +%s) - start )) s"
