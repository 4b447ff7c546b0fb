#!/usr/bin/env bash
# The key tables of the config READMEs are the loaders' own schemas: each README's table between
# "<!-- keys FILE: begin -->" and "<!-- keys FILE: end -->" must be what haul-config-keys FILE
# prints. After changing a schema: build/ci/bench/haul-config-keys --update-readmes .
#   usage: keys_test.sh HAUL_CONFIG_KEYS SOURCE_DIR
set -euo pipefail
keys=$1 src=$2
failed=0
for pair in team:deploy/config/README.md scenario:bench/scenarios/README.md \
            plant:sim/scenarios/README.md drill:tests/drills/README.md; do
  name=${pair%%:*} readme=$src/${pair#*:}
  want=$("$keys" "$name")
  have=$(sed -n "/<!-- keys $name: begin -->/,/<!-- keys $name: end -->/p" "$readme" | sed '1d;$d')
  if [[ -z "$have" ]]; then
    echo "keys_test: $readme: no '<!-- keys $name: begin/end -->' table"; failed=1
  elif [[ "$want" != "$have" ]]; then
    echo "keys_test: $readme: the $name table differs from the schema:"
    diff <(echo "$have") <(echo "$want") | head -20 || true
    failed=1
  else
    echo "keys_test: $name: $(echo "$want" | wc -l) lines match $readme"
  fi
done
[[ $failed -eq 0 ]] || { echo "keys_test: FAILED (haul-config-keys --update-readmes SOURCE_DIR rewrites them)"; exit 1; }
echo "keys_test: passed"
