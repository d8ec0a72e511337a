# The Python package: formation._core (pybind11) beside the pure-Python layer, assembled in
# build/python/formation so that PYTHONPATH=build/python imports it from the build tree.
# Debian's interpreter, whose NumPy and pandas come from the same packages (a python3 of
# pyenv or a venv earlier on PATH would build a module they cannot import).
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the package")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation, so the module runs the same code as the command line.
pybind11_add_module(formation_python MODULE NO_EXTRAS module.cc python_law.cc)
set_target_properties(formation_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/formation)
target_link_libraries(formation_python PRIVATE formation_app)
formation_set_warnings(formation_python)

foreach(file __init__.py __init__.pyi py.typed _cli.py)
  configure_file(formation/${file} ${CMAKE_BINARY_DIR}/python/formation/${file} COPYONLY)
endforeach()
