# Two formation laws built as plug-ins, out of the testbed's tree, against its installed SDK:
#   cmake --install build --prefix "$HOME/.local"          # in the testbed: the SDK
#   cmake -S examples/plugin_law -B /tmp/laws -DCMAKE_PREFIX_PATH="$HOME/.local"
#   cmake --build /tmp/laws
#   build/formation run scene.yaml --plugin /tmp/laws/libpure_pursuit.so
cmake_minimum_required(VERSION 3.16)
project(formation_plugin_laws LANGUAGES CXX)

find_package(formation 0.1 REQUIRED)  # formation::law_api, the header-only SDK

foreach(law pure_pursuit kanayama_plugin)
  # MODULE: a library for dlopen, not for linking.
  add_library(${law} MODULE ${law}.cc)
  target_link_libraries(${law} PRIVATE formation::law_api)
  set_target_properties(${law} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
  target_compile_options(${law} PRIVATE -Wall -Wextra)
endforeach()
