# Cross-process tests of mocap_bridge (issue 6).
