# biomech: client of cavity/ (see DESIGN.md section 8).
add_library(vtrecon_biomech INTERFACE)
target_include_directories(vtrecon_biomech INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtrecon_biomech INTERFACE vtrecon_cavity)
