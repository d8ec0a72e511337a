# One small library per folder; dependencies point one way:
#   common <- input (expressions, YAML reading) <- scene (the read-only Scene)
#          <- core (states, commands, reference path, disturbances, log sinks)
#          <- formation (the seam law_api.h, slot targets, the laws and their registry;
#             plug-ins are dlopen'ed here), plant (Plant interface, ideal backend)
#          <- sim (step loop, metrics, logs, comparison)
#   input <- model (robot files, meshes);  model + plant <- physics (what every rigid-body
#          engine shares: physics/rigid_plant.h; the Bullet engine)
#   physics <- ode (the ODE engine, and its replay of Bullet's wheel targets)
#   model + core <- render (frames)
#   sim + physics + ode <- run
#   run (the run API: backends by name, run and compare a scene, write the run directory)
#     <- sweep (studies of many runs) <- app (CLI)
# The YAML parser is private to the libraries that read files (scene, model, sweep), muParser
# to input's Expression. formation/law_api.h (standard library only) is also the installed SDK
# of plug-in laws; scene reads each law's keys from scene/law_schema.h, which it includes.

configure_file(formation_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/formation_version.h)

add_library(formation_common common/error.cc common/hash.cc common/number_format.cc
                             common/output_file.cc common/input_file.cc
                             common/background_csv.cc common/random.cc
                             common/worker_pool.cc common/lanes.cc
                             common/test_hold.cc)
target_include_directories(formation_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                   ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_package(Threads REQUIRED)
target_link_libraries(formation_common PRIVATE Threads::Threads)
formation_set_warnings(formation_common)

# Reading input files: expressions in t (muParser) and YAML with file/line/key messages.
add_library(formation_input input/expression.cc input/yaml_merge.cc input/yaml_tree.cc)
find_package(PkgConfig REQUIRED)
# libyaml parses every YAML document into input/yaml_tree.h.
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
target_link_libraries(formation_input PUBLIC formation_common
                      PRIVATE muparser::muparser PkgConfig::LIBYAML)
formation_set_warnings(formation_input)

add_library(formation_scene scene/scene_loader.cc scene/overrides.cc scene/law_schema.cc)
target_link_libraries(formation_scene PUBLIC formation_input)
formation_set_warnings(formation_scene)

find_package(tinyobjloader REQUIRED)
add_library(formation_model model/mesh.cc model/robot_model.cc model/model_cache.cc
            model/urdf_model.cc model/urdf_checks.cc)
# URDF robots: Debian's liburdfdom (urdf_parser), and TinyXML for the <gazebo> tags it skips.
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
target_include_directories(formation_model SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(formation_model PUBLIC formation_scene
                      PRIVATE tinyobjloader::tinyobjloader ${urdfdom_LIBRARIES} PkgConfig::TINYXML
                      Eigen3::Eigen)
formation_set_warnings(formation_model)

# Types shared by the formation layer, the backends and the renderer: robot states and
# commands, the reference path, disturbances, what the controllers computed, log sinks.
add_library(formation_core core/reference_path.cc core/disturbance.cc core/obstacles.cc)
target_link_libraries(formation_core PUBLIC formation_scene)
formation_set_warnings(formation_core)

add_library(formation_control formation/targets.cc formation/sliding_mode.cc formation/kanayama.cc
                              formation/laws.cc formation/formation_controller.cc)
target_link_libraries(formation_control PUBLIC formation_core PRIVATE ${CMAKE_DL_LIBS})
formation_set_warnings(formation_control)

add_library(formation_plant plant/ideal_plant.cc)
target_link_libraries(formation_plant PUBLIC formation_core)
formation_set_warnings(formation_plant)

add_library(formation_sim sim/simulator.cc sim/links.cc sim/sensors.cc sim/run_summary.cc sim/trajectory_csv.cc
                          sim/comparison.cc sim/trajectory_reader.cc)
target_link_libraries(formation_sim PUBLIC formation_control formation_plant)
formation_set_warnings(formation_sim)

# Bullet in double precision (Debian's BulletConfig.cmake is broken; pkg-config works).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
add_library(formation_physics physics/tracker.cc physics/rigid_plant.cc physics/bullet_plant.cc physics/partition.cc
                              physics/tracker_csv.cc physics/wheel_replay.cc)
target_link_libraries(formation_physics PUBLIC formation_model formation_plant PRIVATE PkgConfig::BULLET)
formation_set_warnings(formation_physics)

# The Open Dynamics Engine (double precision in Debian): the second physics backend, and the
# replay of Bullet's wheel targets on the same ODE robot (a check of the Bullet backend).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
add_library(formation_ode physics/ode_robot.cc physics/ode_plant.cc physics/ode_replay.cc)
target_link_libraries(formation_ode PUBLIC formation_physics PkgConfig::ODE)
formation_set_warnings(formation_ode)

# `formation plot` and `formation report` look for their scripts next to the executable.
configure_file(plot/plot_run.py ${CMAKE_BINARY_DIR}/plot_run.py COPYONLY)
configure_file(plot/plot_sweep.py ${CMAKE_BINARY_DIR}/plot_sweep.py COPYONLY)
configure_file(plot/report.py ${CMAKE_BINARY_DIR}/report.py COPYONLY)
configure_file(plot/plot_identify.py ${CMAKE_BINARY_DIR}/plot_identify.py COPYONLY)
configure_file(plot/run_files.py ${CMAKE_BINARY_DIR}/run_files.py COPYONLY)

add_library(formation_run run/backends.cc run/identify.cc run/run_directory.cc run/run_scene.cc)
target_link_libraries(formation_run PUBLIC formation_sim formation_physics formation_ode)
formation_set_warnings(formation_run)

add_library(formation_sweep sweep/sweep_file.cc sweep/sweep_runner.cc)
target_link_libraries(formation_sweep PUBLIC formation_run PRIVATE yaml-cpp Threads::Threads)
formation_set_warnings(formation_sweep)

# The law SDK (formation/law_api.h, the seam's types, the Controller base and
# FORMATION_REGISTER_LAW): header-only, installed by `cmake --install` with a CMake package
# config, for plug-in laws built out of tree with find_package(formation) (examples/plugin_law).
add_library(formation_law_api INTERFACE)
target_include_directories(formation_law_api INTERFACE
                           $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(formation_law_api INTERFACE cxx_std_17)
set_target_properties(formation_law_api PROPERTIES EXPORT_NAME law_api)
add_library(formation::law_api ALIAS formation_law_api)
install(FILES formation/law_api.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/formation)
install(TARGETS formation_law_api EXPORT formationTargets)
set(formation_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/formation)
install(EXPORT formationTargets NAMESPACE formation:: DESTINATION ${formation_cmake_dir})
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/formationConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/formationConfig.cmake
                              INSTALL_DESTINATION ${formation_cmake_dir})
# A plug-in built against 0.1 loads into any 0.1.x (the API version is checked at load too).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/formationConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/formationConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/formationConfigVersion.cmake
        DESTINATION ${formation_cmake_dir})
