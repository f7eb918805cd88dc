# Tool-level tests: run the built vtrecon binary (VTRECON_TOOL) and assert exit codes, messages and outputs.
vtrecon_add_test(test_tool
  SOURCES test_tool_check.cpp
  LIBS vtrecon_mesh nlohmann_json::nlohmann_json)
vtrecon_add_test(test_tool_bench
  SOURCES test_tool_bench.cpp
  LIBS nlohmann_json::nlohmann_json)
# vtrecon sequence (issue 17): phantom utterance, fault isolation, SIGKILL + --resume byte identity.
vtrecon_add_test(test_tool_sequence
  SOURCES test_tool_sequence.cpp
  LIBS nlohmann_json::nlohmann_json)
vtrecon_add_test(test_tool_reconstruct
  SOURCES test_tool_reconstruct.cpp
  LIBS vtrecon_mesh nlohmann_json::nlohmann_json)
