# The `formation` command line: every library below it, wired together.
# One file per command, beside what they share (command_support, processes).
add_library(formation_app command_line.cc command_support.cc processes.cc run_command.cc
                          compare_command.cc
                          render_command.cc logged_runs.cc validate_command.cc plot_command.cc
                          sweep_commands.cc report_command.cc identify_command.cc)
formation_include_root(formation_app ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_app PUBLIC formation_run formation_sweep formation_render
                      PRIVATE CLI11::CLI11)
# --python-law runs the command again under the interpreter the Python package is built for.
if(EXISTS /usr/bin/python3)
  set(formation_python_interpreter /usr/bin/python3)
else()
  set(formation_python_interpreter python3)
endif()
target_compile_definitions(formation_app PRIVATE
                           FORMATION_PYTHON="${formation_python_interpreter}")
formation_set_warnings(formation_app)

add_executable(formation main.cc)
target_link_libraries(formation PRIVATE formation_app)
formation_set_warnings(formation)
# build/formation, the path the README uses.
set_target_properties(formation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

