# Team file for the agent's cross-process tests (tests/agent/agent_behaviour_test.sh): robot 1
# as in deploy/config/team.yaml, with stop_ramp_s 0 so the first zero-speed frame after the
# commands stop is due within cmd_timeout_s + one control period. The script rewrites
# @DOMAIN@ and @PROFILES@.
team_name: agent-test
payload: {mocap_body: payload}
dds: {domain_id: @DOMAIN@, profiles_file: @PROFILES@}
robots:
  - id: 1
    mocap_body: robot1
    formation: {x_m: 1.0, y_m: 1.0}
    can: {interface: vcan0, left_node_id: 1, right_node_id: 2, protocol: odrive_cansimple}
    wheel_radius_m: 0.033
    wheel_separation_m: 0.287
    left_direction: 1
    right_direction: -1
    max_wheel_speed_radps: 8.0
    cmd_timeout_s: 0.25
    agent: {control_rate_hz: 50, stop_ramp_s: 0.0, idle_timeout_s: 5.0, heartbeat_timeout_s: 0.3,
            start_timeout_s: 3.0}
planner: {goal: [5.0, 3.0, 0.0]}
