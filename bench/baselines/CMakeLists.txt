# Baselines users would pick instead of VTRecon, as comparison tools (not library API). Built only with
# -DVTRECON_BUILD_BASELINES=ON; scripts/bench_table.sh runs them when they are present (gmsh_volume:
# scripts/volume_compare.sh).
add_executable(alpha_wrap_cavity alpha_wrap_cavity.cpp)
target_link_libraries(alpha_wrap_cavity PRIVATE vtrecon_mesh CGAL::CGAL CLI11::CLI11 nlohmann_json::nlohmann_json)
vtrecon_warnings(alpha_wrap_cavity)

# OpenVDB (Debian: libopenvdb-dev libboost-iostreams-dev) ships its find module in its own cmake folder.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
find_package(OpenVDB QUIET)
if(OpenVDB_FOUND)
  add_executable(openvdb_cavity openvdb_cavity.cpp)
  target_link_libraries(openvdb_cavity PRIVATE vtrecon_mesh OpenVDB::openvdb TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json)
  vtrecon_warnings(openvdb_cavity)
else()
  message(STATUS "OpenVDB not found: bench/baselines/openvdb_cavity not built (apt-get install libopenvdb-dev libboost-iostreams-dev)")
endif()

# Gmsh (Debian: libgmsh-dev) ships no CMake config: find its header and library directly.
find_path(GMSH_INCLUDE_DIR gmsh.h)
find_library(GMSH_LIBRARY gmsh)
if(GMSH_INCLUDE_DIR AND GMSH_LIBRARY)
  add_executable(gmsh_volume gmsh_volume.cpp)
  target_include_directories(gmsh_volume PRIVATE ${GMSH_INCLUDE_DIR})
  target_link_libraries(gmsh_volume PRIVATE vtrecon_mesh ${GMSH_LIBRARY} CLI11::CLI11 nlohmann_json::nlohmann_json)
  vtrecon_warnings(gmsh_volume)
else()
  message(STATUS "Gmsh not found: bench/baselines/gmsh_volume not built (apt-get install libgmsh-dev)")
endif()
