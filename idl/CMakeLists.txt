# DDS types. fastddsgen (Debian's fastddsgen) generates the C++ into the build tree at build
# time; nothing generated is committed. Generated types stay private to this target: the public
# headers (haul/idl/messages.h, haul/idl/topics.h) expose plain haul structs only.
set(HAUL_IDL_FILES geometry robot mocap plan)
set(HAUL_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${HAUL_IDL_GEN_DIR})

set(HAUL_IDL_GENERATED)
foreach(name IN LISTS HAUL_IDL_FILES)
  set(outputs
    ${HAUL_IDL_GEN_DIR}/${name}.h ${HAUL_IDL_GEN_DIR}/${name}.cxx
    ${HAUL_IDL_GEN_DIR}/${name}PubSubTypes.h ${HAUL_IDL_GEN_DIR}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN} -replace -d ${HAUL_IDL_GEN_DIR} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl ${CMAKE_CURRENT_SOURCE_DIR}/geometry.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND HAUL_IDL_GENERATED ${outputs})
endforeach()

# ROS 2 messages (idl/ros2/<package>/msg/<Name>.idl, wire-identical to ROS 2's generated IDL).
# -typeros2 registers ROS 2's DDS type names ("geometry_msgs::msg::dds_::Twist_"); -cs because
# ROS 2 names a member like its type (Twist twist). fastddsgen also writes every included
# file's code next to the one it was asked for; only each file's own outputs are compiled, from
# generated/ros2/<package>/msg/, which is what the generated #includes expect.
set(HAUL_ROS2_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/ros2)
set(HAUL_ROS2_IDL_FILES
  builtin_interfaces/msg/Time std_msgs/msg/Header
  geometry_msgs/msg/Vector3 geometry_msgs/msg/Point geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Pose geometry_msgs/msg/PoseStamped geometry_msgs/msg/PoseWithCovariance
  geometry_msgs/msg/Twist geometry_msgs/msg/TwistWithCovariance nav_msgs/msg/Odometry)
set(HAUL_ROS2_IDL_SOURCES)
foreach(name IN LISTS HAUL_ROS2_IDL_FILES)
  list(APPEND HAUL_ROS2_IDL_SOURCES ${HAUL_ROS2_IDL_DIR}/${name}.idl)
endforeach()
set(HAUL_ROS2_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2)
foreach(name IN LISTS HAUL_ROS2_IDL_FILES)
  get_filename_component(dir ${name} DIRECTORY)
  get_filename_component(stem ${name} NAME)
  set(out ${HAUL_ROS2_GEN_DIR}/${dir})
  file(MAKE_DIRECTORY ${out})
  set(outputs ${out}/${stem}.h ${out}/${stem}.cxx ${out}/${stem}PubSubTypes.h
              ${out}/${stem}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN} -replace -cs -typeros2 -d ${out} -I ${HAUL_ROS2_IDL_DIR}
            ${HAUL_ROS2_IDL_DIR}/${name}.idl
    DEPENDS ${HAUL_ROS2_IDL_SOURCES}
    COMMENT "fastddsgen -typeros2 ${name}.idl"
    VERBATIM)
  list(APPEND HAUL_IDL_GENERATED ${outputs})
endforeach()

# Generated code is not ours: it is compiled without our warning flags, in its own target.
add_library(haul_idl_generated OBJECT ${HAUL_IDL_GENERATED})
set_target_properties(haul_idl_generated PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(haul_idl_generated PUBLIC ${HAUL_IDL_GEN_DIR} ${HAUL_ROS2_GEN_DIR})
target_link_libraries(haul_idl_generated PUBLIC fastcdr fastrtps)

add_library(haul_idl
  src/messages.cc
  src/ros2_messages.cc
  src/ros2_topics.cc
  src/topics.cc
  $<TARGET_OBJECTS:haul_idl_generated>
)
add_library(haul::idl ALIAS haul_idl)
target_include_directories(haul_idl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(haul_idl SYSTEM PRIVATE ${HAUL_IDL_GEN_DIR} ${HAUL_ROS2_GEN_DIR})
target_link_libraries(haul_idl PUBLIC haul::common PRIVATE fastcdr fastrtps)
haul_warnings(haul_idl)

haul_add_test(idl_messages_test SOURCES test/messages_test.cc LIBS haul::idl)
haul_add_test(idl_topics_test SOURCES test/topics_test.cc LIBS haul::idl
  LABELS dds TIMEOUT 60)
target_compile_definitions(idl_topics_test PRIVATE
  HAUL_DDS_PROFILES_FILE="${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml")

# The same ROS 2 IDL for Eclipse Cyclone DDS (a second DDS implementation, as ROS 2's
# rmw_cyclonedds uses): idlc generates C types and topic descriptors, and haul::ros2_cyclone
# (haul/idl/cyclone_ros2.h) registers them under ROS 2's DDS type names. For the programs that
# play ROS 2 nodes (sim/ haul-ros2-base, tests/ros2); haul's own processes never link it.
set(HAUL_CYCLONE_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/cyclone)
set(HAUL_CYCLONE_GENERATED)
foreach(name IN LISTS HAUL_ROS2_IDL_FILES)
  get_filename_component(dir ${name} DIRECTORY)
  get_filename_component(stem ${name} NAME)
  set(out ${HAUL_CYCLONE_GEN_DIR}/${dir})
  file(MAKE_DIRECTORY ${out})
  # -t: no XTypes type information, as rmw_cyclonedds sends none: peers match on the type name.
  # -x final: ROS 2's types are final (plain CDR).
  add_custom_command(
    OUTPUT ${out}/${stem}.c ${out}/${stem}.h
    COMMAND ${CYCLONEDDS_IDLC} -t -x final -I ${HAUL_ROS2_IDL_DIR} -o ${out}
            ${HAUL_ROS2_IDL_DIR}/${name}.idl
    DEPENDS ${HAUL_ROS2_IDL_SOURCES}
    COMMENT "idlc ${name}.idl"
    VERBATIM)
  list(APPEND HAUL_CYCLONE_GENERATED ${out}/${stem}.c)
endforeach()
add_library(haul_ros2_cyclone_generated OBJECT ${HAUL_CYCLONE_GENERATED})
set_target_properties(haul_ros2_cyclone_generated PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(haul_ros2_cyclone_generated PUBLIC ${HAUL_CYCLONE_GEN_DIR})
target_link_libraries(haul_ros2_cyclone_generated PUBLIC CycloneDDS::ddsc)

add_library(haul_ros2_cyclone
  cyclone/src/cyclone_ros2.cc
  $<TARGET_OBJECTS:haul_ros2_cyclone_generated>
)
add_library(haul::ros2_cyclone ALIAS haul_ros2_cyclone)
target_include_directories(haul_ros2_cyclone PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cyclone/include)
target_include_directories(haul_ros2_cyclone SYSTEM PRIVATE ${HAUL_CYCLONE_GEN_DIR})
target_link_libraries(haul_ros2_cyclone PUBLIC haul::idl PRIVATE CycloneDDS::ddsc)
haul_warnings(haul_ros2_cyclone)

haul_add_test(idl_ros2_messages_test SOURCES test/ros2_messages_test.cc LIBS haul::idl)
