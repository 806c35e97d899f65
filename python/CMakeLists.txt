# The Python package `cybercue`: simulate, replay, read_run, ik, fk,
# criterion, identify, frf, loop and cue as functions returning numpy arrays
# and dicts, and the config objects, built from the same library code as the CLI.
# The extension's sources, one file an area: module.cpp (the module: its doc,
# version and constants, and a call of each area's Expose function),
# expose_sim.cpp (simulate, replay, read_run, loop), expose_platform.cpp
# (ik, fk), expose_fidelity.cpp (criterion), expose_ident.cpp (identify, frf),
# config_objects.cpp (the config objects and their loaders), cue_binding.cpp
# (cue), and common.cpp (what they share: argument resolvers, RUN_COLUMNS,
# the InputError -> ValueError translation).
# Built when pybind11 is found (Debian: pybind11-dev, python3-dev). The
# package is python/cybercue/__init__.py plus the extension _cybercue; both
# land in ${CMAKE_BINARY_DIR}/python/cybercue, so
#   PYTHONPATH=build/python python3 -c "import cybercue"
# works from the build tree. `pip install .` (pyproject.toml,
# scikit-build-core, SKBUILD set) installs the package with the shipped
# config/ inside it (docs/python.md).
# The areas python/ may include (the include-graph check, src/CMakeLists.txt).
cybercue_declare_area(python aircraft config cueing fidelity host ident io mpc pilot platform signal task washout)

option(CYBERCUE_BUILD_PYTHON "Build the Python module cybercue (needs pybind11)" ON)
if(NOT CYBERCUE_BUILD_PYTHON)
  return()
endif()

# The system interpreter by default: the Debian packages the module and its
# tests use (python3-dev, python3-numpy, python3-pytest) belong to it, and a
# pyenv or venv python3 earlier on PATH may lack them.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the cybercue module")
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module cybercue is not built (apt-get install pybind11-dev python3-dev)")
  return()
endif()

# The project's static libraries are position-independent
# (CMAKE_POSITION_INDEPENDENT_CODE in CMakeLists.txt), so the extension links
# the same ones as the cybercue command. host::ResolveRun / MakePilot
# (src/host/run_setup.cpp) come from a library of that one file: the host
# area's library would put the transports' LCM and Fast DDS on the link line.
add_library(cybercue_python_run_setup STATIC EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/src/host/run_setup.cpp)
target_compile_options(cybercue_python_run_setup PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(cybercue_python_run_setup PUBLIC cybercue::core)

pybind11_add_module(cybercue_python NO_EXTRAS module.cpp common.cpp config_objects.cpp cue_binding.cpp
                    expose_fidelity.cpp expose_ident.cpp expose_platform.cpp expose_sim.cpp)
set_target_properties(cybercue_python PROPERTIES
  OUTPUT_NAME _cybercue
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/cybercue)
target_compile_options(cybercue_python PRIVATE -Wall -Wextra)
target_link_libraries(cybercue_python PRIVATE cybercue::mpc cybercue_python_run_setup cybercue::cueing cybercue::ident
                      cybercue::core)
# The package's Python part beside the extension (re-copied when it changes).
configure_file(cybercue/__init__.py ${CMAKE_BINARY_DIR}/python/cybercue/__init__.py COPYONLY)

if(SKBUILD)
  # The wheel (pip install .): the package, the extension, and the shipped
  # config/ as cybercue/config, which the package uses for its defaults
  # (__init__.py) unless $CYBERCUE_CONFIG_DIR is set. scikit-build-core
  # copies python/cybercue/ itself (wheel.packages); the rest is installed here.
  install(TARGETS cybercue_python LIBRARY DESTINATION cybercue COMPONENT python)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION cybercue/config COMPONENT python)
endif()

if(BUILD_TESTING)
  # The tests compare each function with the CLI command it mirrors.
  execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE py_test_deps OUTPUT_QUIET ERROR_QUIET)
  if(NOT py_test_deps EQUAL 0)
    message(WARNING "${PYTHON_EXECUTABLE} lacks numpy or pytest (apt-get install python3-numpy "
                    "python3-pytest): the Python module's tests are not added")
  else()
    file(GLOB py_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
    foreach(t IN LISTS py_tests)
      get_filename_component(name ${t} NAME_WE)
      string(REGEX REPLACE "^test_" "" name ${name})
      add_test(NAME python.${name}
               COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
      set_tests_properties(python.${name} PROPERTIES
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;CYBERCUE_BIN=$<TARGET_FILE:cybercue>;CYBERCUE_CONFIG_DIR=${PROJECT_SOURCE_DIR}/config;CYBERCUE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
      set_tests_properties(python.${name} PROPERTIES LABELS "python;integration")
    endforeach()
  endif()
endif()
