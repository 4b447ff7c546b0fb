# haul::planner: MR.CAP's centroid factor graph on Ceres, and the per-robot mapping.
add_library(haul_planner
  src/problem.cc
  src/factors.cc
  src/planner.cc
  src/formation.cc
  src/detour.cc
)
add_library(haul::planner ALIAS haul_planner)
target_include_directories(haul_planner
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(haul_planner PUBLIC haul::common PRIVATE Ceres::ceres)
haul_warnings(haul_planner)
