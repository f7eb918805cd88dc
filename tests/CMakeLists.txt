# One GoogleTest executable per module folder (tests/<module>/), so that a change recompiles and relinks little.
# vtrecon_add_test(NAME sources... LIBS libs...)
function(vtrecon_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    VTRECON_SHARED_DIR="${VTRECON_SHARED_DIR}"
    VTRECON_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    VTRECON_TOOL="$<TARGET_FILE:vtrecon>")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
  vtrecon_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES TIMEOUT 900)
  add_dependencies(${name} vtrecon)
endfunction()

foreach(module geom mesh cavity acoustics biomech viewer_offscreen pipeline tool robustness)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
