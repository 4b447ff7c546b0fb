#!/usr/bin/env bash
# `cmake --install` into a temporary prefix puts everything where deploy/README.md says, with
# the units' paths made the prefix's; every unit passes `systemd-analyze verify` (Debian's
# systemd; no systemd needs to run) with no message at all, and a unit with one typo does not;
# the sysusers file makes the user haul; the installed team file loads; a reinstall keeps a
# lab's edited config. Bounded: about 10 s.
#   usage: deploy_install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d /tmp/haul-install.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
fail() { echo "deploy_install_test: FAILED: $*"; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$prefix/install.log" ||
  { cat "$prefix/install.log"; fail "cmake --install failed"; }
units=$prefix/lib/systemd/system
conf=$prefix/etc/haul
for f in bin/haul-agent bin/haul-planner bin/haul-mocap-bridge bin/haul-sim bin/haul-launch \
         bin/haul-bench bin/haul-security bin/haul-can-up lib/sysusers.d/haul.conf \
         lib/systemd/system/haul-agent@.service lib/systemd/system/haul-can@.service \
         lib/systemd/system/haul-agent@.service.d/can.conf \
         lib/systemd/system/haul-planner.service lib/systemd/system/haul-mocap-bridge.service \
         lib/systemd/system/haul-discovery-server.service etc/haul/config/team.yaml \
         etc/haul/dds/haul_profiles.xml etc/haul/can.env share/haul/team.yaml \
         share/doc/haul/deploy/README.md share/doc/haul/deploy/security/README.md; do
  [[ -e $prefix/$f ]] || fail "not installed: $f"
done
[[ -d $conf/security ]] || fail "no $conf/security folder"
[[ -x $prefix/bin/haul-security ]] || fail "haul-security is not executable"

# The units run this prefix's binaries with this prefix's team file.
grep -qx "ExecStart=$prefix/bin/haul-agent --config $conf/config/team.yaml --robot %i" \
  "$units/haul-agent@.service" || fail "haul-agent@.service does not name this install's paths"
grep -qx "ExecStopPost=$prefix/bin/haul-agent --config $conf/config/team.yaml --robot %i --stop-motors" \
  "$units/haul-agent@.service" || fail "haul-agent@.service has no --stop-motors ExecStopPost="
! grep -qE '(^|[ =-])(/usr/local/bin|/etc/haul)/' "$units"/*.service ||
  fail "a unit still names /usr/local/bin or /etc/haul"

# verify UNIT_DIR: systemd-analyze verify of every unit (templates through an instance); any
# message at all is a failure, since systemd only warns about unknown keys and bad values.
verify() {
  (cd "$1" && systemd-analyze verify --man=no ./haul-agent@1.service ./haul-can@can0.service \
    ./haul-planner.service ./haul-mocap-bridge.service ./haul-discovery-server.service 2>&1)
}
out=$(verify "$units") || fail "systemd-analyze verify failed: $out"
[[ -z $out ]] || fail "systemd-analyze verify says: $out"
echo "systemd-analyze verify: every unit clean"
# The check can fail: a copy with one misspelt key must not pass.
cp -r "$units" "$prefix/broken"
sed -i 's/^WatchdogSec=1$/WatchdogSecs=1/' "$prefix/broken/haul-agent@.service"
out=$(verify "$prefix/broken") || true
[[ $out == *"Unknown key 'WatchdogSecs'"* ]] || fail "a misspelt key passed systemd-analyze verify: '$out'"
echo "systemd-analyze verify on a broken copy: $out"

# The static user: systemd-sysusers makes it in a scratch root.
mkdir -p "$prefix/root/etc"
systemd-sysusers --root="$prefix/root" "$prefix/lib/sysusers.d/haul.conf" >/dev/null 2>&1 ||
  fail "systemd-sysusers rejected haul.conf"
grep -q "^haul:x:[0-9]*:[0-9]*:.*:/var/lib/haul:/usr/sbin/nologin$" "$prefix/root/etc/passwd" ||
  fail "haul.conf did not make the user haul: $(cat "$prefix/root/etc/passwd")"

# The installed team file loads, its profiles file beside it.
"$prefix/bin/haul-agent" --config "$conf/config/team.yaml" --robot 1 --can can0 --dry-run \
  --twist 0.1,0 >/dev/null || fail "the installed team file does not load"
grep -q "profiles_file: ../dds/haul_profiles.xml" "$conf/config/team.yaml" ||
  fail "the installed team file does not point at ../dds/haul_profiles.xml"

# A reinstall keeps what the lab changed.
echo "# edited by the lab" >>"$conf/config/team.yaml"
cmake --install "$build" --prefix "$prefix" >"$prefix/install2.log"
grep -q "edited by the lab" "$conf/config/team.yaml" || fail "a reinstall replaced the lab's team.yaml"
grep -q "Keeping: $conf/config/team.yaml" "$prefix/install2.log" || fail "the reinstall did not say it kept team.yaml"
echo "deploy_install_test: PASSED"
