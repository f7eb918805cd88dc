# acoustics: area functions, transmission-line model, formants, synthesis (DESIGN.md section 8). SI units inside.
add_library(vtrecon_acoustics
  src/area_function.cpp
  src/tube_model.cpp
  src/find_formants.cpp
  src/synthesize_vowel.cpp
  src/plot_spectrum.cpp
  src/analyse_tract.cpp
  src/synthesize_utterance.cpp
)
target_include_directories(vtrecon_acoustics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_acoustics PUBLIC vtrecon_cavity nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SNDFILE PkgConfig::FFTW3 PkgConfig::CAIRO)
vtrecon_warnings(vtrecon_acoustics)
