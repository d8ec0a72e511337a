find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per unit; tests/ mirrors src/.
function(formation_add_test name source)
  add_executable(${name} ${source} ${ARGN})
  target_link_libraries(${name} PRIVATE formation_app GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FORMATION_BINARY="$<TARGET_FILE:formation>")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  formation_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

formation_add_test(fast_math_test common/fast_math_test.cc)
formation_add_test(scene_loader_test scene/scene_loader_test.cc)
formation_add_test(expression_test scene/expression_test.cc)
formation_add_test(sliding_mode_test formation/sliding_mode_test.cc)
formation_add_test(ideal_plant_test plant/ideal_plant_test.cc)
formation_add_test(robot_model_test model/robot_model_test.cc)
formation_add_test(tracker_test physics/tracker_test.cc)
formation_add_test(bullet_plant_test physics/bullet_plant_test.cc)
formation_add_test(simulator_test sim/simulator_test.cc)
formation_add_test(trajectory_csv_test sim/trajectory_csv_test.cc)
formation_add_test(render_test render/render_test.cc)
formation_add_test(cli_test app/cli_test.cc)
add_dependencies(cli_test formation)
