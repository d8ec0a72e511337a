find_package(GTest REQUIRED)
find_package(PNG REQUIRED)
include(GoogleTest)

# One test executable per unit; tests/ mirrors src/. LINKS: the libraries under test, the only
# ones it links (with what they link): a unit test of common/ links no engine, GL or Python.
# A test that only runs the formation executable links none. RESOURCE_LOCK R: its tests never
# run at the same time as others holding R (under ctest -j).
function(formation_add_test name source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "RESOURCE_LOCK" "LINKS")
  add_executable(${name} ${source} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${arg_LINKS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FORMATION_BINARY="$<TARGET_FILE:formation>")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  formation_set_warnings(${name})
  # The tests' temporary directories (::testing::TempDir()) under this build directory: two
  # builds tested at once on one machine (build/ and build-sanitize/) never share one.
  set(properties ENVIRONMENT "TEST_TMPDIR=${formation_test_tmp}")
  if(arg_RESOURCE_LOCK)
    list(APPEND properties RESOURCE_LOCK ${arg_RESOURCE_LOCK})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()
set(formation_test_tmp ${CMAKE_BINARY_DIR}/test_tmp)
file(MAKE_DIRECTORY ${formation_test_tmp})

formation_add_test(fast_math_test common/fast_math_test.cc LINKS formation_common)
formation_add_test(number_format_test common/number_format_test.cc LINKS formation_common)
formation_add_test(worker_pool_test common/worker_pool_test.cc LINKS formation_common)
formation_add_test(random_test common/random_test.cc LINKS formation_common)
formation_add_test(scene_loader_test scene/scene_loader_test.cc LINKS formation_scene)
formation_add_test(expression_test input/expression_test.cc LINKS formation_input)
formation_add_test(yaml_tree_test input/yaml_tree_test.cc LINKS formation_input)
formation_add_test(overrides_test scene/overrides_test.cc LINKS formation_scene)
formation_add_test(sliding_mode_test formation/sliding_mode_test.cc LINKS formation_formation formation_laws)
formation_add_test(kanayama_test formation/kanayama_test.cc LINKS formation_run formation_laws)
formation_add_test(moving_slot_test formation/moving_slot_test.cc LINKS formation_formation formation_laws)
formation_add_test(obstacles_test core/obstacles_test.cc LINKS formation_core)
formation_add_test(ideal_plant_test plant/ideal_plant_test.cc LINKS formation_run)
formation_add_test(robot_model_test model/robot_model_test.cc LINKS formation_model)
formation_add_test(urdf_model_test model/urdf_model_test.cc LINKS formation_run)
formation_add_test(tracker_test physics/tracker_test.cc LINKS formation_rigid)
formation_add_test(rigid_plant_test physics/rigid_plant_test.cc LINKS formation_run formation_physics_checks)
formation_add_test(mujoco_plant_test physics/mujoco_plant_test.cc LINKS formation_run formation_physics_checks)
formation_add_test(partition_test physics/partition_test.cc LINKS formation_rigid)
formation_add_test(engine_replay_test physics/engine_replay_test.cc LINKS formation_ode formation_bullet formation_mujoco
                   formation_physics_checks)
formation_add_test(simulator_test sim/simulator_test.cc LINKS formation_run)
formation_add_test(links_test sim/links_test.cc LINKS formation_sim)
formation_add_test(sensors_test sim/sensors_test.cc LINKS formation_sim)
formation_add_test(trajectory_csv_test sim/trajectory_csv_test.cc LINKS formation_sim)
formation_add_test(comparison_test sim/comparison_test.cc LINKS formation_sim)
formation_add_test(render_test render/render_test.cc LINKS formation_render)
formation_add_test(replay_scene_test render/replay_scene_test.cc LINKS formation_render)
formation_add_test(run_scene_test run/run_scene_test.cc LINKS formation_run)
formation_add_test(identify_test run/identify_test.cc LINKS formation_run)
formation_add_test(sweep_test sweep/sweep_test.cc LINKS formation_sweep)
add_dependencies(sweep_test formation)
# The Slurm round trip starts a real one-node cluster (tools/slurm_local.sh, which installs
# slurm-wlm and munge when missing); it needs root. One cluster at a time: two would install
# the packages at once (dpkg's lock) and share the node's ports.
formation_add_test(slurm_test sweep/slurm_test.cc RESOURCE_LOCK local_slurm)
add_dependencies(slurm_test formation)
formation_add_test(cli_test app/cli_test.cc)
formation_add_test(robots_cli_test app/robots_cli_test.cc)
formation_add_test(bad_input_test app/bad_input_test.cc)
formation_add_test(golden_test golden/golden_test.cc LINKS formation_common)
formation_add_test(fuzz_regression_test app/fuzz_regression_test.cc LINKS formation_sim formation_model)
formation_add_test(fault_test app/fault_test.cc)
add_dependencies(fault_test formation)
formation_add_test(run_directory_test app/run_directory_test.cc)
add_dependencies(run_directory_test formation)
add_executable(libm_fingerprint golden/libm_fingerprint.cc)
formation_set_warnings(libm_fingerprint)
add_dependencies(golden_test formation libm_fingerprint)
target_compile_definitions(golden_test PRIVATE
  FORMATION_LIBM_FINGERPRINT="$<TARGET_FILE:libm_fingerprint>")
target_link_libraries(golden_test PRIVATE PNG::PNG)  # decodes frames to compare pixels
add_dependencies(bad_input_test formation)
add_dependencies(cli_test formation)
add_dependencies(robots_cli_test formation)
# Plug-in laws: the examples (built here against the in-tree SDK) and two made for the tests.
foreach(plugin kanayama_plugin pure_pursuit)
  add_library(test_${plugin} MODULE ${PROJECT_SOURCE_DIR}/examples/plugin_law/${plugin}.cc)
endforeach()
add_library(test_throwing_law MODULE app/plugins/throwing_law.cc)
add_library(test_no_entry MODULE app/plugins/no_entry.cc)
add_library(test_throwing_anything MODULE app/plugins/throwing_anything.cc)
add_library(test_old_api MODULE app/plugins/old_api.cc)
add_library(test_turn_rate MODULE app/plugins/turn_rate_law.cc)
# The same law again in another library: two plug-ins that give one law's name.
add_library(test_throwing_again MODULE app/plugins/throwing_law.cc)
foreach(plugin test_kanayama_plugin test_pure_pursuit test_throwing_law test_no_entry
               test_throwing_anything test_throwing_again test_old_api test_turn_rate)
  target_link_libraries(${plugin} PRIVATE formation_law_api)
  set_target_properties(${plugin} PROPERTIES CXX_VISIBILITY_PRESET hidden)
  formation_set_warnings(${plugin})
endforeach()
formation_add_test(plugin_test app/plugin_test.cc)
add_dependencies(plugin_test formation test_kanayama_plugin test_pure_pursuit test_throwing_law
                 test_no_entry test_throwing_anything test_throwing_again test_old_api
                 test_turn_rate)
add_dependencies(slurm_test test_kanayama_plugin)
target_compile_definitions(slurm_test PRIVATE
  FORMATION_KANAYAMA_PLUGIN="$<TARGET_FILE:test_kanayama_plugin>")
target_compile_definitions(plugin_test PRIVATE
  FORMATION_KANAYAMA_PLUGIN="$<TARGET_FILE:test_kanayama_plugin>"
  FORMATION_PURE_PURSUIT_PLUGIN="$<TARGET_FILE:test_pure_pursuit>"
  FORMATION_THROWING_PLUGIN="$<TARGET_FILE:test_throwing_law>"
  FORMATION_THROWING_ANYTHING_PLUGIN="$<TARGET_FILE:test_throwing_anything>"
  FORMATION_OLD_API_PLUGIN="$<TARGET_FILE:test_old_api>"
  FORMATION_TURN_RATE_PLUGIN="$<TARGET_FILE:test_turn_rate>"
  FORMATION_THROWING_AGAIN_PLUGIN="$<TARGET_FILE:test_throwing_again>"
  FORMATION_NO_ENTRY_PLUGIN="$<TARGET_FILE:test_no_entry>")
# The SDK as a user gets it: installed, then the examples built out of tree against it.
add_test(NAME plugin_sdk_out_of_tree
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/plugin_sdk_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(plugin_sdk_out_of_tree PROPERTIES TIMEOUT 300)

# Reports opened in headless Chromium (tools/test.sh installs it).
formation_add_test(report_test report/report_test.cc)
add_dependencies(report_test formation)

# The layering check (tools/check_layers.sh, which CI also runs on the tree) against copies of
# the tree made to break it.
add_test(NAME check_layers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(check_layers PROPERTIES TIMEOUT 120)
# No circle between files (tools/check_circles.sh): the libraries as built, and a made-up ring.
add_test(NAME check_circles
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_circles_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(check_circles PROPERTIES TIMEOUT 120)

# The Python package (python/) under pytest, against the command line.
if(TARGET formation_python)
  add_test(NAME python_package
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_package PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FORMATION_BINARY=$<TARGET_FILE:formation>;FORMATION_SOURCE_DIR=${PROJECT_SOURCE_DIR};FORMATION_TEST_PLUGIN=$<TARGET_FILE:test_kanayama_plugin>"
    TIMEOUT 600)
  add_test(NAME python_pip_install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install_test.sh ${PROJECT_SOURCE_DIR}
                   ${Python3_EXECUTABLE})
  set_tests_properties(python_pip_install PROPERTIES TIMEOUT 1200)
endif()
