# Sourced by cross-process test scripts: run the rest of the script in a private network
# namespace with only loopback up, when this user may make one, so no test traffic leaves the
# machine.
#
#   source "$(dirname "$0")/../lib/private_netns.sh"
#   haul_private_netns NAME "$@"   # re-execs the script under `unshare -n` (once), brings lo
#                                  # up, and says which network the test runs on
#   haul_in_private_netns          # true inside the namespace (for namespace-only set-up)

haul_in_private_netns() { [[ "${HAUL_IN_NETNS:-}" == 1 ]]; }

haul_private_netns() {
  local name=$1
  shift
  if ! haul_in_private_netns && unshare -n true 2>/dev/null; then
    export HAUL_IN_NETNS=1
    exec unshare -n bash "$0" "$@"
  fi
  if haul_in_private_netns; then
    ip link set lo up
    echo "$name: running in a private network namespace (loopback only)"
  else
    echo "$name: no rights for a private network namespace; using the host's loopback"
  fi
}
