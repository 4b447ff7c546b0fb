# What `cmake --install` puts on a planner host or a robot (deploy/README.md):
#   PREFIX/bin                     haul-agent, haul-planner, haul-mocap-bridge, haul-sim,
#                                  haul-launch, haul-bench, haul-security, haul-can-up
#   PREFIX/lib/systemd/system      the units of deploy/systemd/, their paths made this install's
#   PREFIX/lib/sysusers.d/haul.conf  the static user `haul`
#   CONFDIR/config/team.yaml, CONFDIR/dds/haul_profiles.xml, CONFDIR/can.env, CONFDIR/security/
#                                  (kept when they exist: a lab's edits survive a reinstall)
#   PREFIX/share/haul/             pristine copies of those defaults
#   PREFIX/share/doc/haul/deploy/  deploy/README.md, deploy/security/README.md
# CONFDIR is /etc/haul for the prefixes /usr/local (the default) and /usr, else PREFIX/etc/haul;
# HAUL_INSTALL_CONFDIR and HAUL_INSTALL_UNITDIR override it and the unit folder. The prefix is
# the install's (`cmake --install build --prefix P` works), so the units are written then.
include(GNUInstallDirs)
set(HAUL_INSTALL_CONFDIR "" CACHE PATH
  "Where the configs go (empty: /etc/haul for the prefix /usr or /usr/local, else PREFIX/etc/haul)")
set(HAUL_INSTALL_UNITDIR "" CACHE PATH
  "Where the systemd units go (empty: PREFIX/lib/systemd/system)")

install(TARGETS haul_agent haul_planner_main haul_mocap_bridge_main haul_sim_main
                haul_launch_cli haul_bench_cli
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS security/haul-security systemd/haul-can-up DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/deploy)
install(FILES security/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/deploy/security)
install(FILES config/team.yaml config/can.env dds/haul_profiles.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/haul)

install(CODE "
  set(HAUL_DEPLOY_SOURCE_DIR \"${CMAKE_CURRENT_SOURCE_DIR}\")
  set(HAUL_INSTALL_CONFDIR \"${HAUL_INSTALL_CONFDIR}\")
  set(HAUL_INSTALL_UNITDIR \"${HAUL_INSTALL_UNITDIR}\")
  set(HAUL_INSTALL_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(HAUL_INSTALL_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")
")
install(SCRIPT InstallDeploy.cmake)
