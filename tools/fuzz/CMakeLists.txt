# libFuzzer targets (clang only): configure a separate build with
#   CXX=clang++-14 cmake -S . -B build-fuzz -DFORMATION_FUZZ=ON
# tools/fuzz.sh does that and runs each target for a bounded time.
foreach(target scene_fuzz expression_fuzz model_fuzz trajectory_fuzz urdf_fuzz)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE formation_model formation_scene formation_sim)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
# urdf_fuzz loads its URDFs beside the shipped Burger's meshes, and its sidecars beside its URDF.
target_compile_definitions(urdf_fuzz PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
