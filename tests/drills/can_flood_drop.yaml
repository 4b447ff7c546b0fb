# CAN bus saturation and frame loss: 6000 foreign frames a second for 10 s (with the team's own
# ~1300 frames/s, ~90 % of a 1 Mbit/s bus), and meanwhile 10 % of the simulator's frames lost
# both ways (commands not heard, heartbeats and encoder estimates not sent). Every 100th flood
# frame is an error frame (controller problem: TX error warning, as a saturated bus raises),
# which the agents hear and count. On a real vcan0 (run_drills_vcan.sh: 500 kbit/s, a 128-frame
# queue) the flood also fills the transmit queue (ENOBUFS). The mission may
# complete, or an agent may call a controller silent (three heartbeats lost in a row) and the
# team stop safely; either way nothing crashes.
drill: can_flood_drop
description: a flood of foreign frames (every 100th an error frame) on the bus and 10 % of our frames dropped; the mission completes or stops safely, nothing crashes
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 120
sim_events:
  - {time_s: 8.0, type: can_flood, rate_hz: 6000, duration_s: 10.0, can_id: 0x7FF, error_every: 100}
  - {time_s: 8.0, type: can_drop, fraction: 0.1, duration_s: 10.0}
measure: {}
criteria:
  outcome: goal_or_stopped
  collision_free: true
  no_crash: true
