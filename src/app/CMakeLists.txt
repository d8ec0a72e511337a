# The `formation` command line: every library below it, wired together.
add_library(formation_app commands.cc sweep_commands.cc report_command.cc identify_command.cc)
target_link_libraries(formation_app PUBLIC formation_run formation_sweep formation_render)
formation_set_warnings(formation_app)

add_executable(formation main.cc)
target_link_libraries(formation PRIVATE formation_app CLI11::CLI11)
formation_set_warnings(formation)
# build/formation, the path the README uses.
set_target_properties(formation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

