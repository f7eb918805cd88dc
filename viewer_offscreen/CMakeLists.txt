# viewer_offscreen: client of cavity/ (see DESIGN.md section 8).
add_library(vtrecon_viewer_offscreen INTERFACE)
target_include_directories(vtrecon_viewer_offscreen INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_viewer_offscreen INTERFACE vtrecon_cavity)
