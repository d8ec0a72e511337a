# The off-screen renderer: stage 1 (frame_scene: what to draw, no GL), stage 2
# (gl_rasterizer: OSMesa), PNG writing on worker threads, and frame sequences.
# GL and libpng are private to this library.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
# OSMesa's headers only: the library is opened with dlopen when frames are rendered.
pkg_check_modules(OSMESA REQUIRED osmesa)

add_library(formation_render frame_scene.cc gl_rasterizer.cc png_writer.cc frame_recorder.cc)
target_include_directories(formation_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(formation_render
  PUBLIC formation_core formation_model Eigen3::Eigen
  PRIVATE PNG::PNG Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(formation_render PRIVATE ${OSMESA_INCLUDE_DIRS})
formation_set_warnings(formation_render)
