# Google Benchmark suites: speed is measured here, never asserted in tests. Not run by ctest; run the executables
# (Release build) and read their counters. vtrecon_add_bench(NAME SOURCES ... LIBS ...)
function(vtrecon_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    VTRECON_SHARED_DIR="${VTRECON_SHARED_DIR}"
    VTRECON_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    VTRECON_TOOL="$<TARGET_FILE:vtrecon>")
  vtrecon_warnings(${name})
endfunction()

vtrecon_add_bench(bench_slicing SOURCES bench_slicing.cpp LIBS vtrecon_cavity)
vtrecon_add_bench(bench_boundary SOURCES bench_boundary.cpp LIBS vtrecon_cavity)
vtrecon_add_bench(bench_loft SOURCES bench_loft.cpp LIBS vtrecon_cavity vtrecon_biomech)
vtrecon_add_bench(bench_render SOURCES bench_render.cpp LIBS vtrecon_viewer_offscreen vtrecon_biomech vtrecon_mesh)
vtrecon_add_bench(bench_volume SOURCES bench_volume.cpp LIBS vtrecon_mesh vtrecon_cavity vtrecon_biomech)
vtrecon_add_bench(bench_frame SOURCES bench_frame.cpp LIBS vtrecon_cavity vtrecon_biomech)
vtrecon_add_bench(bench_scaling SOURCES bench_scaling.cpp LIBS vtrecon_cavity vtrecon_biomech TBB::tbb)
vtrecon_add_bench(bench_sequence SOURCES bench_sequence.cpp LIBS vtrecon_cavity vtrecon_biomech)
vtrecon_add_bench(bench_acoustics3d SOURCES bench_acoustics3d.cpp LIBS vtrecon_acoustics)
vtrecon_add_bench(bench_stages SOURCES bench_stages.cpp LIBS vtrecon_cavity vtrecon_biomech vtrecon_mesh)
vtrecon_add_bench(bench_biomech SOURCES bench_biomech.cpp LIBS vtrecon_biomech vtrecon_mesh)

option(VTRECON_BUILD_BASELINES "Build the comparison baselines in bench/baselines (CGAL alpha wrap, OpenVDB)" OFF)
if(VTRECON_BUILD_BASELINES)
  add_subdirectory(baselines)
endif()
