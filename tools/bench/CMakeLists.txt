find_package(benchmark REQUIRED)

add_executable(ideal_bench ideal_bench.cc)
target_link_libraries(ideal_bench PRIVATE formation_app benchmark::benchmark)
target_compile_definitions(ideal_bench PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
formation_set_warnings(ideal_bench)
set_target_properties(ideal_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(bullet_bench bullet_bench.cc)
target_link_libraries(bullet_bench PRIVATE formation_app formation_physics_checks benchmark::benchmark)
target_compile_definitions(bullet_bench PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
formation_set_warnings(bullet_bench)
set_target_properties(bullet_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Accuracy tables, not timings: step responses against the lag model, solver iterations, the
# wheel-target replays on kinematics and in ODE.
add_executable(physics_envelope physics_envelope.cc)
target_link_libraries(physics_envelope PRIVATE formation_app formation_physics_checks)
target_compile_definitions(physics_envelope PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
formation_set_warnings(physics_envelope)
set_target_properties(physics_envelope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(sweep_bench sweep_bench.cc)
target_link_libraries(sweep_bench PRIVATE formation_app benchmark::benchmark)
target_compile_definitions(sweep_bench PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
formation_set_warnings(sweep_bench)
set_target_properties(sweep_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The reference law of the Python-law benchmark (tools/bench/python_law_bench.py).
add_library(bench_hold_law MODULE hold_law.cc)
target_link_libraries(bench_hold_law PRIVATE formation_law_api)
set_target_properties(bench_hold_law PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                                                CXX_VISIBILITY_PRESET hidden)
formation_set_warnings(bench_hold_law)

add_executable(robot_model_bench robot_model_bench.cc)
target_link_libraries(robot_model_bench PRIVATE formation_app benchmark::benchmark)
target_compile_definitions(robot_model_bench PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
formation_set_warnings(robot_model_bench)
set_target_properties(robot_model_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
