# Cross-process and vcan tests of robot_agent (issue 5).
