#!/usr/bin/env python3
"""Judges systemd_guest_test.sh's records: candump -L of vcan0 (frames.log), `systemctl show`
sampled every 50 ms while the check waits (show.txt), the check's actions (events.txt) and the final `systemctl show`
of each unit. Prints the guest figures and exits 1 naming every criterion missed.

    systemd_guest_judge.py REPORT_DIR AGENT_UNIT_FILE
"""
import re
import struct
import sys

HEARTBEAT, SET_AXIS_STATE, SET_INPUT_VEL = 0x01, 0x07, 0x0D
CLOSED_LOOP, IDLE = 8, 1
SD_EVENT_ACCURACY_S = 0.25  # systemd's timers: sd-event's DEFAULT_ACCURACY_USEC


def read_frames(path):
    """(t, node, cmd, data) of every data frame; candump -L: (T) IFACE ID#DATA."""
    frames = []
    for line in open(path):
        m = re.match(r"\((\d+\.\d+)\) \S+ ([0-9A-F]{3})#([0-9A-F]*)", line)
        if m:
            can_id = int(m.group(2), 16)
            frames.append((float(m.group(1)), can_id >> 5, can_id & 0x1F,
                           bytes.fromhex(m.group(3))))
    return frames


def read_polls(path):
    """unit -> [(t, {property: value})] from show.txt."""
    polls = {}
    for line in open(path):
        parts = line.split()
        if len(parts) < 3:
            continue
        props = dict(p.split("=", 1) for p in parts[2:] if "=" in p)
        polls.setdefault(parts[1], []).append((float(parts[0]), props))
    return polls


def read_events(path):
    events = []
    for line in open(path):
        t, _, what = line.rstrip("\n").partition(" ")
        events.append((float(t), what))
    return events


def event_time(events, prefix):
    return next((t for t, what in events if what.startswith(prefix)), None)


def event_pid(events, t):
    """The pid named by the event at time t ("SIGKILL haul-agent@1 pid 612")."""
    return re.search(r"pid (\d+)", next(w for te, w in events if te == t)).group(1)


def read_show(path):
    return dict(line.rstrip("\n").split("=", 1) for line in open(path) if "=" in line)


def unit_seconds(text):
    """systemd's "1s", "500ms", "1min 30s" as seconds."""
    if re.fullmatch(r"[\d.]+", text.strip()):
        return float(text)
    scale = {"min": 60.0, "s": 1.0, "ms": 1e-3, "us": 1e-6}
    return sum(float(n) * scale[u] for n, u in re.findall(r"([\d.]+)(min|ms|us|s)", text))


def unit_setting(path, key):
    for line in open(path):
        if line.startswith(key + "="):
            return line.split("=", 1)[1].strip()
    raise SystemExit(f"systemd_guest_judge: no {key}= in {path}")


class Judge:
    def __init__(self, report, unit_file):
        self.frames = read_frames(f"{report}/frames.log")
        self.polls = read_polls(f"{report}/show.txt")
        self.events = read_events(f"{report}/events.txt")
        self.agent1 = read_show(f"{report}/agent1-show.txt")
        self.agent2 = read_show(f"{report}/agent2-show.txt")
        self.can = read_show(f"{report}/can-show.txt")
        self.vcan0 = open(f"{report}/vcan0.txt").read()
        self.watchdog_s = unit_seconds(unit_setting(unit_file, "WatchdogSec"))
        self.restart_s = unit_seconds(unit_setting(unit_file, "RestartSec"))
        self.burst = int(unit_setting(unit_file, "StartLimitBurst"))
        self.missed, self.figures = [], []

    def expect(self, ok, what):
        print(("ok      " if ok else "MISSED  ") + what)
        if not ok:
            self.missed.append(what)

    def first(self, unit, after, test):
        """The first poll of `unit` at or after `after` whose properties pass `test`."""
        return next(((t, p) for t, p in self.polls.get(unit, []) if t >= after and test(p)),
                    (None, None))

    def can_unit(self):
        t_added = event_time(self.events, "vcan0 added")
        t, _ = self.first("haul-can@vcan0", t_added or 0, lambda p: p["ActiveState"] == "active")
        self.expect(self.can.get("ActiveState") == "active" and t is not None,
                    "haul-can@vcan0 active once vcan0 appeared")
        self.expect(",UP" in self.vcan0 and "qlen 128" in self.vcan0,
                    "vcan0 up with the unit's txqueuelen 128")

    def closed_loop_time(self, after):
        """When both of robot 1's controllers (nodes 1, 2) have said CLOSED_LOOP_CONTROL."""
        seen = {}
        for t, node, cmd, data in self.frames:
            if t >= after and cmd == HEARTBEAT and node in (1, 2) and len(data) >= 5:
                if data[4] == CLOSED_LOOP and node not in seen:
                    seen[node] = t
        return max(seen.values()) if len(seen) == 2 else None

    def ready_in_closed_loop(self):
        t_start = event_time(self.events, "start haul-agent@1")
        t_sim = event_time(self.events, "start haul-sim")
        waiting = [p for t, p in self.polls.get("haul-agent@1", []) if t_start <= t < t_sim]
        self.expect(bool(waiting) and all(p["ActiveState"] == "activating" for p in waiting),
                    "haul-agent@1 activating, not active, while no controller answers")
        t_closed = self.closed_loop_time(t_sim)
        t_active, _ = self.first("haul-agent@1", t_start, lambda p: p["ActiveState"] == "active")
        self.expect(t_closed is not None and t_active is not None and t_active >= t_closed,
                    "haul-agent@1 active (READY=1) only after both controllers are in closed loop")
        if t_closed is not None and t_active is not None:
            self.figures.append(f"READY {t_active - t_closed:.3f} s after closed loop (guest)")
        return t_active

    def watchdog(self):
        """From systemd's own monotonic stamps in the samples: the hung agent's exit within
        WatchdogSec of its last watchdog ping, and the new agent started within RestartSec of
        the unit entering auto-restart (systemd runs ExecStopPost= between the two; that time
        is reported). systemd arms both timers on sd-event with its default accuracy, 250 ms
        (DEFAULT_ACCURACY_USEC: it may fire that much late, to coalesce wake-ups), on any
        machine; that is the slack."""
        t_stop = event_time(self.events, "SIGSTOP haul-agent@1")
        pid = event_pid(self.events, t_stop)
        # Its last ping, as systemd saw it while the agent was stopped (or just before).
        before = [p for t, p in self.polls.get("haul-agent@1", [])
                  if p["MainPID"] == pid and p["Result"] != "watchdog"]
        _, killed = self.first("haul-agent@1", t_stop, lambda p: p["Result"] == "watchdog")
        _, waiting = self.first("haul-agent@1", t_stop, lambda p: p["SubState"] == "auto-restart")
        _, new = self.first("haul-agent@1", t_stop, lambda p: p["MainPID"] not in ("0", pid))
        us = lambda p, key: int(p.get(key, "0")) * 1e-6
        if not (before and killed and waiting and new):
            self.expect(False, "the watchdog kill and the restart seen in the samples")
            return
        ping = us(before[-1], "WatchdogTimestampMonotonic")
        exit_s = us(waiting, "ExecMainExitTimestampMonotonic")
        sched = us(waiting, "StateChangeTimestampMonotonic")
        start = us(new, "ExecMainStartTimestampMonotonic")
        self.expect(ping > 0 and 0 < exit_s - ping <= self.watchdog_s + SD_EVENT_ACCURACY_S,
                    f"the SIGSTOPped agent killed by the watchdog (Result=watchdog) "
                    f"{exit_s - ping:.3f} s after its last ping, within WatchdogSec = "
                    f"{self.watchdog_s:g} s (+ sd-event's 0.25 s)")
        self.expect(0 < start - sched <= self.restart_s + SD_EVENT_ACCURACY_S,
                    f"the new agent started {start - sched:.3f} s after auto-restart, within "
                    f"RestartSec = {self.restart_s:g} s (+ sd-event's 0.25 s)")
        self.figures.append(f"last ping to exit {exit_s - ping:.3f} s, ExecStopPost= and "
                            f"restart scheduling {sched - exit_s:.3f} s, auto-restart to new "
                            f"agent {start - sched:.3f} s, last ping to new agent "
                            f"{start - ping:.3f} s (guest)")

    def stop_post(self):
        t_kill = event_time(self.events, "SIGKILL haul-agent@1")
        pid = event_pid(self.events, t_kill)
        t_new, _ = self.first("haul-agent@1", t_kill, lambda p: p["MainPID"] not in ("0", pid))
        end = t_new if t_new is not None else float("inf")
        after = [(t, n, c, d) for t, n, c, d in self.frames if t_kill < t < end]
        for node in (1, 2):
            zero = [t for t, n, c, d in after if n == node and c == SET_INPUT_VEL
                    and struct.unpack("<f", d[:4])[0] == 0.0]
            idle = [t for t, n, c, d in after if n == node and c == SET_AXIS_STATE
                    and struct.unpack("<I", d[:4])[0] == IDLE]
            self.expect(bool(zero) and bool(idle),
                        f"after the SIGKILL, node {node} got zero speed and idle (ExecStopPost=)")
            if zero:
                self.figures.append(f"node {node} zero speed {zero[0] - t_kill:.3f} s after SIGKILL (guest)")

    def crash_loop(self):
        # systemd 252 says "Start request repeated too quickly" and leaves Result at the last
        # failure's (signal): the start limit shows as a failed unit that Restart=on-failure
        # no longer restarts, after StartLimitBurst starts.
        pids = {p["MainPID"] for t, p in self.polls.get("haul-agent@2", []) if p["MainPID"] != "0"}
        over = event_time(self.events, "crash loop over")
        last = [p for t, p in self.polls.get("haul-agent@2", []) if over and t >= over - 3.0]
        self.expect(self.agent2.get("Restart") == "on-failure" and
                    self.agent2.get("ActiveState") == "failed" and bool(last) and
                    all(p["ActiveState"] == "failed" for p in last),
                    "the crash loop of haul-agent@2 ends failed, not restarted for 3 s though "
                    "Restart=on-failure")
        self.expect(len(pids) == self.burst, f"haul-agent@2 started StartLimitBurst = {self.burst} "
                    f"times, no more (saw {len(pids)})")

    def hardening(self, t_active):
        a = self.agent1
        self.expect(a.get("User") == "haul" and "AF_CAN" in a.get("RestrictAddressFamilies", "") and
                    a.get("CapabilityBoundingSet", "") in ("", "0") and
                    a.get("NoNewPrivileges") == "yes" and a.get("ProtectSystem") == "strict",
                    "haul-agent@1 ran as haul, AF_CAN allowed, no capabilities, ProtectSystem=strict")
        self.expect(t_active is not None, "so hardened, it opened its CAN socket (it reached READY)")

    def run(self):
        self.can_unit()
        t_active = self.ready_in_closed_loop()
        self.watchdog()
        self.stop_post()
        self.crash_loop()
        self.hardening(t_active)
        for f in self.figures:
            print("figure  " + f)
        if self.missed:
            print("systemd_guest_test: FAILED: " + "; ".join(self.missed))
            return 1
        print("systemd_guest_test: PASSED")
        return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: systemd_guest_judge.py REPORT_DIR AGENT_UNIT_FILE")
    sys.exit(Judge(sys.argv[1], sys.argv[2]).run())
