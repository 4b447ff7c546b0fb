#!/usr/bin/env python3
"""Did the flood drill on SocketCAN exercise what only a kernel CAN stack gives? From the agents'
counters (haul-agent --counters, written at exit into the run's logs/):
  - error frames reached the agents (their sockets' CAN_RAW_ERR_FILTER lets them in);
  - a full transmit queue: some agent's send met ENOBUFS (counted as back pressure), and it
    went on (the drill's own criteria say how the mission ended);
  - the can-raw filters: no agent was handed a frame outside its own nodes' ids, though the bus
    carried the flood's foreign frames.

    flood_exercised.py DRILL_REPORT_DIR
"""
import glob
import json
import sys


def main(report):
    files = sorted(glob.glob(f"{report}/logs/agent_*_counters.json"))
    if not files:
        print(f"flood_exercised: no agent counters in {report}/logs")
        return 1
    agents = [json.load(open(f)) for f in files]
    for a in agents:
        print(f"flood_exercised: robot {a['robot']} on {a['bus']}: heard {a['frames_heard']} frames, "
              f"{a['foreign_frames']} foreign, {a['bus_error_frames']} error frames, "
              f"{a['send_back_pressure']} sends met a full queue of {a['frames_sent']}")
    missed = []
    if not all(a["bus"].startswith("socketcan:") for a in agents):
        missed.append("an agent was not on SocketCAN")
    if sum(a["bus_error_frames"] for a in agents) == 0:
        missed.append("no error frame reached an agent")
    if sum(a["send_back_pressure"] for a in agents) == 0:
        missed.append("no agent met a full transmit queue (ENOBUFS)")
    if any(a["foreign_frames"] != 0 for a in agents):
        missed.append("a foreign frame got through an agent's can-raw filters")
    if missed:
        print("flood_exercised: MISSED: " + "; ".join(missed))
        return 1
    print("flood_exercised: error frames, ENOBUFS and can-raw filters all exercised")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: flood_exercised.py DRILL_REPORT_DIR")
    sys.exit(main(sys.argv[1]))
