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

# Generated code is not ours: it is compiled without our warning flags, in its own target.
add_library(haul_idl_generated OBJECT ${HAUL_IDL_GENERATED})
set_target_properties(haul_idl_generated PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(haul_idl_generated PUBLIC ${HAUL_IDL_GEN_DIR})
target_link_libraries(haul_idl_generated PUBLIC fastcdr fastrtps)

add_library(haul_idl
  src/messages.cc
  src/topics.cc
  $<TARGET_OBJECTS:haul_idl_generated>
)
add_library(haul::idl ALIAS haul_idl)
target_include_directories(haul_idl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(haul_idl SYSTEM PRIVATE ${HAUL_IDL_GEN_DIR})
target_link_libraries(haul_idl PUBLIC haul::common PRIVATE fastcdr fastrtps)
haul_warnings(haul_idl)

haul_add_test(idl_messages_test SOURCES test/messages_test.cc LIBS haul::idl)
haul_add_test(idl_topics_test SOURCES test/topics_test.cc LIBS haul::idl
  LABELS dds TIMEOUT 60)
target_compile_definitions(idl_topics_test PRIVATE
  HAUL_DDS_PROFILES_FILE="${PROJECT_SOURCE_DIR}/deploy/dds/haul_profiles.xml")
