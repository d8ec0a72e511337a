# One small library per folder; dependencies point one way:
#   common <- scene <- formation (control law)
#                   <- plant (backends)  <- sim (step loop, logs) <- app (CLI)
# The YAML parser is private to scene, muParser to scene's Expression.

configure_file(formation_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/formation_version.h)

add_library(formation_common common/error.cc common/number_format.cc)
target_include_directories(formation_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                   ${CMAKE_CURRENT_BINARY_DIR}/generated)
formation_set_warnings(formation_common)

add_library(formation_scene scene/scene_loader.cc scene/expression.cc)
target_link_libraries(formation_scene PUBLIC formation_common PRIVATE yaml-cpp muparser::muparser)
formation_set_warnings(formation_scene)

add_library(formation_control formation/sliding_mode.cc)
target_link_libraries(formation_control PUBLIC formation_scene)
formation_set_warnings(formation_control)

add_library(formation_plant plant/disturbance.cc plant/ideal_plant.cc)
target_link_libraries(formation_plant PUBLIC formation_scene)
formation_set_warnings(formation_plant)

add_library(formation_sim sim/simulator.cc sim/run_summary.cc sim/trajectory_csv.cc)
find_package(Threads REQUIRED)
target_link_libraries(formation_sim PUBLIC formation_control formation_plant PRIVATE Threads::Threads)
formation_set_warnings(formation_sim)

add_library(formation_app app/commands.cc)
target_link_libraries(formation_app PUBLIC formation_sim)
formation_set_warnings(formation_app)

add_executable(formation app/main.cc)
target_link_libraries(formation PRIVATE formation_app CLI11::CLI11)
formation_set_warnings(formation)
# build/formation, the path the README uses.
set_target_properties(formation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# `formation plot` looks for its script next to the executable.
configure_file(plot/plot_run.py ${CMAKE_BINARY_DIR}/plot_run.py COPYONLY)
