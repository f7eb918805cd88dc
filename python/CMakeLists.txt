# The `vtrecon` Python package: the native module _vtrecon (pybind11) plus pure-Python parts (the public API in
# vtrecon/__init__.py, Dask sweeps in vtrecon/sweep.py, type stubs). Assembled in <build>/python/vtrecon, so
# PYTHONPATH=<build>/python imports it from the build tree; `cmake --install` copies it to
# <prefix>/${VTRECON_PYTHON_INSTALL_DIR}/vtrecon. docs/python.md.
pybind11_add_module(_vtrecon MODULE NO_EXTRAS  # no LTO: the static libraries are not LTO objects
  src/module.cpp
  src/bind_mesh.cpp
  src/bind_scene.cpp
  src/bind_reconstruct.cpp
  src/bind_volume.cpp
  src/bind_acoustics.cpp
  src/bind_render.cpp
  src/bind_phantom.cpp
)
target_compile_definitions(_vtrecon PRIVATE VTRECON_VERSION="${PROJECT_VERSION}")
target_link_libraries(_vtrecon PRIVATE vtrecon_mesh vtrecon_cavity vtrecon_acoustics vtrecon_biomech
  vtrecon_viewer_offscreen)
vtrecon_warnings(_vtrecon)
set(VTRECON_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)
set_target_properties(_vtrecon PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VTRECON_PYTHON_BUILD_DIR}/vtrecon)
set(vtrecon_python_files __init__.py __init__.pyi _vtrecon.pyi sweep.py sweep.pyi py.typed)
foreach(f ${vtrecon_python_files})
  configure_file(vtrecon/${f} ${VTRECON_PYTHON_BUILD_DIR}/vtrecon/${f} COPYONLY)
endforeach()

# Not the interpreter's own site-packages: a prefix install must not write into /usr. Add
# <prefix>/${VTRECON_PYTHON_INSTALL_DIR} to PYTHONPATH (docs/python.md).
set(VTRECON_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH "Python package folder, relative to the prefix")
install(TARGETS _vtrecon LIBRARY DESTINATION ${VTRECON_PYTHON_INSTALL_DIR}/vtrecon COMPONENT python)
list(TRANSFORM vtrecon_python_files PREPEND vtrecon/)
install(FILES ${vtrecon_python_files} DESTINATION ${VTRECON_PYTHON_INSTALL_DIR}/vtrecon COMPONENT python)

# pytest from ctest, one ctest entry per test file. Exit code 5 (pytest collected nothing, e.g. every test was
# deselected) is reported by ctest as skipped, not as a pass or a failure.
if(VTRECON_BUILD_TESTS)
  file(GLOB vtrecon_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${vtrecon_python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${name} PROPERTIES
      SKIP_RETURN_CODE 5 TIMEOUT 1200
      ENVIRONMENT "PYTHONPATH=${VTRECON_PYTHON_BUILD_DIR};VTRECON_TOOL=$<TARGET_FILE:vtrecon>;VTRECON_SOURCE_DIR=${CMAKE_SOURCE_DIR};VTRECON_SHARED_DIR=${VTRECON_SHARED_DIR}")
  endforeach()
endif()
