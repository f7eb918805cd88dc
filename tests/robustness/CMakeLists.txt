# Robustness: the hostile corpus (tests/hostile, docs/robustness.md) through the vtrecon tool, and the fuzz seeds
# and findings (tests/fuzz) replayed through the readers.
vtrecon_add_test(test_hostile
  SOURCES test_hostile.cpp
  LIBS vtrecon_mesh nlohmann_json::nlohmann_json)
# The area-function reader is compiled in from its source (it needs nothing else of acoustics or cavity), so this
# test links the mesh module only and the sanitizer build can run it early.
vtrecon_add_test(test_fuzz_regressions
  SOURCES test_fuzz_regressions.cpp ${CMAKE_SOURCE_DIR}/acoustics/src/area_function.cpp
  LIBS vtrecon_mesh)
target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_SOURCE_DIR}/tests/fuzz
  ${CMAKE_SOURCE_DIR}/cavity/include ${CMAKE_SOURCE_DIR}/acoustics/include)
# Same input, same bytes: the tool's outputs on one core and on two (taskset), surfaces, tets, PNGs, acoustics.
vtrecon_add_test(test_determinism
  SOURCES test_determinism.cpp
  LIBS vtrecon_mesh)
# Budgets that stop runaway work (docs/robustness.md), each tripped by a case.
vtrecon_add_test(test_budgets
  SOURCES test_budgets.cpp
  LIBS vtrecon_cavity vtrecon_mesh vtrecon_acoustics vtrecon_biomech)
target_include_directories(test_budgets PRIVATE ${CMAKE_SOURCE_DIR}/tests/cavity ${CMAKE_SOURCE_DIR}/tests/biomech)
