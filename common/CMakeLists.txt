add_library(haul_common
  src/checks.cc
  src/se2.cc
  src/clock.cc
  src/bounds.cc
  src/yaml_config.cc
  src/dds.cc
  src/handshake_watch.cc
  src/dds_security.cc
  src/team_config.cc
  src/team_schema.cc
  src/diff_drive.cc
  src/flags.cc
  src/process.cc
  src/stats.cc
  src/schema.cc
  src/json_writer.cc
)
add_library(haul::common ALIAS haul_common)
target_include_directories(haul_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(haul_common PRIVATE yaml-cpp fastrtps fastcdr OpenSSL::Crypto)
haul_warnings(haul_common)

haul_add_test(common_handshake_watch_test SOURCES test/handshake_watch_test.cc LIBS haul::common)
target_include_directories(common_handshake_watch_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
haul_add_test(common_flags_test SOURCES test/flags_test.cc LIBS haul::common)
haul_add_test(common_schema_test SOURCES test/schema_test.cc LIBS haul::common)
haul_add_test(common_process_test SOURCES test/process_test.cc LIBS haul::common)
haul_add_test(common_assert_test SOURCES test/assert_test.cc LIBS haul::common)
haul_add_test(common_checks_test SOURCES test/checks_test.cc LIBS haul::common)
haul_add_test(common_se2_test SOURCES test/se2_test.cc LIBS haul::common)
haul_add_test(common_clock_test SOURCES test/clock_test.cc LIBS haul::common)
haul_add_test(common_yaml_config_test SOURCES test/yaml_config_test.cc LIBS haul::common)
haul_add_test(common_team_config_test SOURCES test/team_config_test.cc LIBS haul::common)
target_compile_definitions(common_team_config_test PRIVATE HAUL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
haul_add_test(common_diff_drive_test SOURCES test/diff_drive_test.cc LIBS haul::common)
haul_add_test(common_dds_profiles_test SOURCES test/dds_profiles_test.cc LIBS haul::common)
target_compile_definitions(common_dds_profiles_test PRIVATE
  HAUL_DDS_PROFILES_FILE="${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml")
haul_add_test(common_dds_security_test SOURCES test/dds_security_test.cc LIBS haul::common
  LABELS dds TIMEOUT 60)
if(TARGET common_dds_security_test)
  target_compile_definitions(common_dds_security_test PRIVATE
    HAUL_SECURITY_SCRIPT="${PROJECT_SOURCE_DIR}/deploy/security/haul-security"
    HAUL_DDS_PROFILES_FILE="${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml")
endif()
