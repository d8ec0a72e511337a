# Project-wide build options. Every option is prefixed FORMATION_.
option(FORMATION_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(FORMATION_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FORMATION_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FORMATION_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(FORMATION_FUZZ "Build the libFuzzer targets (clang; instruments every library)" OFF)

# One helper sets the warnings of every project target, so no target can drift.
function(formation_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor
                                           -Wold-style-cast -Woverloaded-virtual)
  if(FORMATION_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(FORMATION_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FORMATION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Results must not depend on how the compiler chooses to fuse multiply-adds: same scene, same
# numbers, on every x86-64 machine.
add_compile_options(-ffp-contract=off)
# We never trap on floating-point exceptions; saying so lets GCC if-convert (and so vectorise)
# loops with divisions in conditional expressions. Results are unchanged: no reassociation,
# NaN and infinities keep their IEEE meaning.
add_compile_options(-fno-trapping-math)

# Each library sees the headers of the layers it links, and no others: its folder (or, for the
# law SDK, its one header) is linked into an include root of its own,
# build/include_roots/<library>/, which it exports. An #include of a layer a library does not
# link fails to compile (tools/check_layers.sh also checks the direction between layers).
function(formation_include_root target path)
  set(root ${CMAKE_BINARY_DIR}/include_roots/${target})
  get_filename_component(name ${path} NAME)
  if(ARGC GREATER 2)
    set(link ${root}/${ARGV2}/${name})  # a header under a folder name: formation/law_api.h
  else()
    set(link ${root}/${name})
  endif()
  get_filename_component(parent ${link} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${path} ${link} SYMBOLIC)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${root}>)
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()
