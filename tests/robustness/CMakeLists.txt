# Robustness: the hostile corpus (tests/hostile, docs/robustness.md) through the vtrecon tool, and the fuzz seeds
# and findings (tests/fuzz) replayed through the readers.
vtrecon_add_test(test_hostile
  SOURCES test_hostile.cpp
  LIBS vtrecon_mesh nlohmann_json::nlohmann_json)
vtrecon_add_test(test_fuzz_regressions
  SOURCES test_fuzz_regressions.cpp
  LIBS vtrecon_mesh vtrecon_acoustics)
target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_SOURCE_DIR}/tests/fuzz)
# Same input, same bytes: the tool's outputs on one core and on two (taskset), surfaces, tets, PNGs, acoustics.
vtrecon_add_test(test_determinism
  SOURCES test_determinism.cpp
  LIBS vtrecon_mesh)
