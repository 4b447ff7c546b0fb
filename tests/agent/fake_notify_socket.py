#!/usr/bin/env python3
"""Plays systemd's notify socket for haul-agent's tests, and judges what arrived.

  fake_notify_socket.py listen SOCKET LOG TIMEOUT_S
      binds a datagram socket at the path SOCKET (what NOTIFY_SOCKET names) and writes one line
      per message to LOG: "WALL_NS MESSAGE" (one line per NAME=VALUE of the message)
  fake_notify_socket.py check LOG WATCHDOG_USEC [STOPPED_NS CONTINUED_NS]
      READY=1 arrived; after it, WATCHDOG=1 pings came at the rate the agent chose from
      WATCHDOG_USEC (systemd's WatchdogSec): never closer than a fifth of it, never further
      apart than half of it while the process ran; none while it was stopped (SIGSTOP between
      STOPPED_NS and CONTINUED_NS, wall clock ns), and again within half of it after SIGCONT.
      Prints what it measured; exit 0 when all hold, 1 otherwise.
Only Debian's python3, no packages.
"""
import socket
import sys


def listen(path, log_path, timeout_s):
    import time
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    s.bind(path)
    s.settimeout(float(timeout_s))
    with open(log_path, "w", buffering=1) as log:
        while True:
            try:
                data = s.recv(4096)
            except socket.timeout:
                return 0
            now = time.time_ns()
            for item in data.decode(errors="replace").split("\n"):
                if item:
                    log.write("%d %s\n" % (now, item))


def check(log_path, watchdog_usec, stopped_ns=None, continued_ns=None):
    events = []
    with open(log_path) as log:
        for line in log:
            t, _, message = line.rstrip("\n").partition(" ")
            events.append((int(t), message))
    ready = [t for t, m in events if m == "READY=1"]
    if not ready:
        print("fake_notify_socket: FAILED: no READY=1")
        return 1
    pings = [t for t, m in events if m == "WATCHDOG=1" and t >= ready[0]]
    watchdog_ns = int(watchdog_usec) * 1000
    ok = True

    def running(t0, t1):
        return stopped_ns is None or t1 <= stopped_ns or t0 >= continued_ns

    gaps = [(a, b) for a, b in zip(pings, pings[1:])]
    run_gaps = [b - a for a, b in gaps if running(a, b)]
    if len(run_gaps) < 5:
        print("fake_notify_socket: FAILED: only %d WATCHDOG=1 pings while running" % len(pings))
        return 1
    print("fake_notify_socket: %d pings; while running: gap min %.0f ms, median %.0f ms, "
          "max %.0f ms (WatchdogSec %.0f ms)" %
          (len(pings), min(run_gaps) / 1e6, sorted(run_gaps)[len(run_gaps) // 2] / 1e6,
           max(run_gaps) / 1e6, watchdog_ns / 1e6))
    if min(run_gaps) < watchdog_ns / 5:
        print("fake_notify_socket: FAILED: pings closer than WatchdogSec / 5")
        ok = False
    if max(run_gaps) > watchdog_ns / 2:
        print("fake_notify_socket: FAILED: a gap over WatchdogSec / 2 while running")
        ok = False
    if stopped_ns is not None:
        # The last ping may be in flight as SIGSTOP lands: allow 50 ms for it.
        during = [t for t in pings if stopped_ns + 50e6 < t < continued_ns]
        after = [t for t in pings if t >= continued_ns]
        print("fake_notify_socket: stopped for %.0f ms: %d pings then; first ping %s after "
              "SIGCONT" % ((continued_ns - stopped_ns) / 1e6, len(during),
                           "%.0f ms" % ((after[0] - continued_ns) / 1e6) if after else "never"))
        if during:
            print("fake_notify_socket: FAILED: pings while the process was stopped")
            ok = False
        if not after or after[0] - continued_ns > watchdog_ns / 2:
            print("fake_notify_socket: FAILED: no ping within WatchdogSec / 2 of SIGCONT")
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) >= 5 and sys.argv[1] == "listen":
        sys.exit(listen(sys.argv[2], sys.argv[3], sys.argv[4]))
    if len(sys.argv) in (4, 6) and sys.argv[1] == "check":
        extra = [int(v) for v in sys.argv[4:6]]
        sys.exit(check(sys.argv[2], sys.argv[3], *extra))
    print(__doc__, file=sys.stderr)
    sys.exit(2)
