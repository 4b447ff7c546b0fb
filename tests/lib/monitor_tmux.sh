# Sourced by the test scripts that watch haul-monitor in a real terminal: a tmux server of the
# test's own (its socket in the test's work directory), one detached 160x50 session.
#
#   source "$(dirname "$0")/../lib/monitor_tmux.sh"
#   monitor_start WORK_DIR haul-monitor --config TEAM --domain ID   # in a detached session
#   monitor_capture > screen.txt      # what the terminal shows now (tmux capture-pane -p)
#   monitor_quit                      # presses q; true when the monitor exited 0 within 3 s
#   monitor_stop                      # kills the tmux server (for the EXIT trap)

monitor_start() {
  HAUL_MONITOR_WORK=$1
  shift
  local cmd
  printf -v cmd '%q ' "$@"
  # The exit status lands in a file: the session ends with the monitor.
  tmux -S "$HAUL_MONITOR_WORK/tmux.sock" new-session -d -s monitor -x 160 -y 50 \
    "$cmd; echo \$? > $HAUL_MONITOR_WORK/monitor.rc"
}

monitor_capture() {
  tmux -S "$HAUL_MONITOR_WORK/tmux.sock" capture-pane -p -t monitor
}

monitor_quit() {
  tmux -S "$HAUL_MONITOR_WORK/tmux.sock" send-keys -t monitor q
  local i
  for i in $(seq 30); do
    [[ -s $HAUL_MONITOR_WORK/monitor.rc ]] && break
    sleep 0.1
  done
  [[ -s $HAUL_MONITOR_WORK/monitor.rc && $(cat "$HAUL_MONITOR_WORK/monitor.rc") == 0 ]]
}

monitor_stop() {
  if [[ -n ${HAUL_MONITOR_WORK:-} ]]; then
    tmux -S "$HAUL_MONITOR_WORK/tmux.sock" kill-server 2>/dev/null || true
  fi
}
