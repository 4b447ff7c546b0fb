# One motor controller latches an axis error (MOTOR_FAILED) and drops to idle, as an ODrive
# does. Its agent reads it in the next heartbeat (heartbeat_period_s), latches a fault (Estop to
# that axis, the other wheel held at zero) and reports it in RobotStatus; the planner stops the
# whole team (on_robot_loss: stop) and ends the mission, exit 3. A short drill: the mission ends
# at the fault.
drill: motor_fault_error
description: one virtual ODrive axis reports an error; its agent reports the fault and the planner stops the team within 200 ms
team: ../../sim/scenarios/exp3_team.yaml
scenario: ../../sim/scenarios/exp3_demo.yaml
timeout_s: 60
sim_events:
  - {time_s: 8.0, type: controller_error, robot: 3, side: left, axis_error: 0x40}
measure:
  detect: agent3:fault
  safe: commanded_stop
criteria:
  outcome: stopped
  max_detect_s: 0.2
  max_safe_s: 0.2
  collision_free: true
  no_crash: true
