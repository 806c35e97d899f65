cmake_minimum_required(VERSION 3.25)
# C is needed: SUNDIALS' exported config refers to MPI::MPI_C.
project(cybercue VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Position-independent code everywhere, so the Python module (python/) links
# the same static libraries as the CLI instead of compiling copies.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CYBERCUE_BUILD_BENCH "Build the Google Benchmark targets in bench/" ON)
# Unity batches for the area libraries and the cybercue executable: their files
# share most headers (Eigen, yaml-cpp, the area's own), which a batch parses
# once. A clean build (scripts/test.sh, scripts/demo.sh, the ASan stage) turns
# it on; off by default, so an edit recompiles one file and a file that misses
# an include of its own fails to build.
option(CYBERCUE_UNITY_BUILD "Compile the area libraries and the cybercue executable in unity batches" OFF)
include(CTest)

# Hardening builds (docs/hardening.md), applied to every target below:
#   -DCYBERCUE_SANITIZE=address,undefined   (scripts/sanitize.sh asan, build-asan)
#   -DCYBERCUE_SANITIZE=thread              (scripts/sanitize.sh tsan, build-tsan)
#   -DCYBERCUE_FUZZ=ON with clang++-16      (scripts/fuzz.sh, build-fuzz): the
#       libraries get -fsanitize=fuzzer-no-link,address,undefined and fuzz/
#       builds one libFuzzer executable per loader.
# Undefined behaviour aborts (-fno-sanitize-recover) so that it fails the test.
set(CYBERCUE_SANITIZE "" CACHE STRING
    "Sanitizers for every target, comma-separated (address,undefined | thread); empty: none")
# UBSan checks to leave out of CYBERCUE_SANITIZE (-fno-sanitize=<list>).
# scripts/sanitize.sh asan passes null,alignment: they double GCC's compile
# time of the Eigen-heavy files (docs/hardening.md, "Measured stage times"),
# ASan still reports a null dereference, and the fuzz stage keeps them.
set(CYBERCUE_SANITIZE_SKIP "" CACHE STRING
    "Sanitizer checks to leave out of CYBERCUE_SANITIZE, comma-separated (e.g. null,alignment); empty: none")
option(CYBERCUE_LONG_TESTS "Also build and register the minutes-long tests (cybercue_test LONG: the identifier's 1000-identification Monte Carlo)" OFF)
option(CYBERCUE_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
set(cybercue_san "${CYBERCUE_SANITIZE}")
if(CYBERCUE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CYBERCUE_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-16")
  endif()
  set(cybercue_san "fuzzer-no-link,address,undefined")
endif()
if(cybercue_san)
  add_compile_options(-fsanitize=${cybercue_san} -fno-omit-frame-pointer)
  string(REPLACE "fuzzer-no-link," "" cybercue_san_link "${cybercue_san}")
  add_link_options(-fsanitize=${cybercue_san_link})
  if(cybercue_san MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12's vptr check breaks LCM's own subscription callback (lcm-cpp-impl.hpp):
      # scripts/sanitizers/gcc_vptr_lcm_repro.cpp segfaults with -fsanitize=vptr
      # alone and is clean without it and under clang's vptr check (build-fuzz).
      add_compile_options(-fno-sanitize=vptr)
    endif()
  endif()
  if(CYBERCUE_SANITIZE_SKIP AND NOT CYBERCUE_FUZZ)
    add_compile_options(-fno-sanitize=${CYBERCUE_SANITIZE_SKIP})
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(NLopt 2.7 CONFIG REQUIRED)
find_package(fastrtps REQUIRED)
find_package(fastcdr REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(SDL2 2.26 REQUIRED CONFIG)  # the pilot station: display and stick (cockpit)
find_package(PkgConfig REQUIRED)
include(cmake/proxsuite.cmake)  # ProxQP for the MPC cueing block (header-only, from the venv)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Where the shipped config lives, so the CLI finds its defaults from a build tree.
set(CYBERCUE_SOURCE_CONFIG_DIR "${CMAKE_SOURCE_DIR}/config")

add_subdirectory(msg)
add_subdirectory(src)
add_subdirectory(apps/cybercue)
add_subdirectory(python)  # the Python module; skipped with a message when pybind11 is absent
include(cmake/install.cmake)  # install rules, the CMake package, cpack -G DEB

# The declared area graph (src/CMakeLists.txt), for the include-graph check.
get_property(CYBERCUE_AREA_GRAPH GLOBAL PROPERTY CYBERCUE_AREA_GRAPH)
list(JOIN CYBERCUE_AREA_GRAPH "\n" CYBERCUE_AREA_GRAPH_TEXT)
file(WRITE ${CMAKE_BINARY_DIR}/area_graph.txt "${CYBERCUE_AREA_GRAPH_TEXT}\n")

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(CYBERCUE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(CYBERCUE_FUZZ)
  add_subdirectory(fuzz)
endif()
