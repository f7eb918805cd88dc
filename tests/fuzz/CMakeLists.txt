# libFuzzer harnesses (clang; configured by scripts/fuzz.sh with -DVTRECON_BUILD_FUZZERS=ON in build-fuzz/).
# The readers are compiled here from their own sources, not by linking the whole vtrecon_mesh (whose Mesh_3 and
# PMP translation units the readers never call), so that a fuzz build takes minutes, not the full build's time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VTRECON_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++ cmake ...")
endif()
set(src ${CMAKE_SOURCE_DIR})
add_library(vtrecon_fuzz_readers STATIC
  ${src}/mesh/src/io.cpp
  ${src}/mesh/src/weld.cpp
  ${src}/mesh/src/labels.cpp
  ${src}/mesh/src/scene.cpp
  ${src}/mesh/src/scene_io.cpp
  ${src}/mesh/src/fem_io.cpp
  ${src}/mesh/src/read_tet_mesh.cpp
  ${src}/mesh/src/tet_mesh.cpp
  ${src}/acoustics/src/area_function.cpp
)
target_include_directories(vtrecon_fuzz_readers PUBLIC
  ${src}/geom/include ${src}/mesh/include ${src}/cavity/include ${src}/acoustics/include)
target_link_libraries(vtrecon_fuzz_readers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json assimp::assimp TBB::tbb)

foreach(target obj ply assimp scene fem_ansys fem_tetgen msh area_function)
  add_executable(fuzz_${target} fuzz_harness.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE VTRECON_FUZZ_TARGET=fuzz_${target})
  target_link_libraries(fuzz_${target} PRIVATE vtrecon_fuzz_readers)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  vtrecon_warnings(fuzz_${target})
endforeach()
