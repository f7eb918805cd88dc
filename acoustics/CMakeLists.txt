# acoustics: client of cavity/ (see DESIGN.md section 8).
add_library(vtrecon_acoustics INTERFACE)
target_include_directories(vtrecon_acoustics INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_acoustics INTERFACE vtrecon_cavity)
