# The off-screen renderer: stage 1 (frame_scene: what to draw, no GL), stage 2
# (gl_rasterizer, in an OSMesa or EGL context), PNG writing on worker threads, and frame sequences.
# GL and libpng are private to this library.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
# GL and EGL headers only (libgl-dev, libegl-dev): OSMesa and EGL are opened with dlopen
# when frames are rendered (gl_context.h), and OSMesa's few entry points are declared in
# osmesa_context.cc, so a Mesa without OSMesa builds too.
find_path(GLCOREARB_INCLUDE_DIR GL/glcorearb.h)
find_path(EGL_INCLUDE_DIR EGL/egl.h)
if(NOT GLCOREARB_INCLUDE_DIR OR NOT EGL_INCLUDE_DIR)
  message(FATAL_ERROR "the renderer needs the GL and EGL headers: apt-get install libgl-dev libegl-dev")
endif()

add_library(formation_render frame_scene.cc gl_context.cc osmesa_context.cc egl_context.cc
  gl_rasterizer.cc png_writer.cc frame_recorder.cc replay_scene.cc)
formation_include_root(formation_render ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_render
  PUBLIC formation_core formation_model Eigen3::Eigen
  PRIVATE PNG::PNG Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(formation_render PRIVATE ${GLCOREARB_INCLUDE_DIR} ${EGL_INCLUDE_DIR})
formation_set_warnings(formation_render)
