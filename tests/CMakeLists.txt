# One GoogleTest executable per module folder (tests/<module>/), so that a change recompiles and relinks little.
# vtrecon_add_test(NAME sources... LIBS libs...)
# Tests that run the tool find it at VTRECON_TOOL; building any test builds the tool first unless this is OFF
# (scripts/test_asan.sh builds a subset of the tests without the whole tool).
option(VTRECON_TESTS_DEPEND_ON_TOOL "Every test target depends on the vtrecon tool" ON)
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
  if(VTRECON_TESTS_DEPEND_ON_TOOL)
    add_dependencies(${name} vtrecon)
  endif()
endfunction()

foreach(module geom mesh cavity acoustics biomech viewer_offscreen pipeline tool robustness)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The CMake package: install into a fresh prefix, build tests/package/consumer against it and run it; import the
# installed Python package when it was built.
add_test(NAME package_install COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_install -DPYTHON=${Python_EXECUTABLE}
  -DPYTHON_DIR=${VTRECON_PYTHON_INSTALL_DIR} -P ${CMAKE_SOURCE_DIR}/tests/package/test_install.cmake)
set_tests_properties(package_install PROPERTIES TIMEOUT 900)
