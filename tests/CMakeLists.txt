# One GoogleTest executable per tests/<area>/<thing>_test.cpp, described where
# it lives: tests/<area>/CMakeLists.txt has one call per executable,
#
#   cybercue_test(<thing>_test KIND <kind> [SLOW] [SERIAL] [COSTLY] [CLI] [LONG] DEPS <area>...)
#
#   KIND    unit         one block or a chain of blocks in-process, quick: the
#                        inner loop is `ctest --test-dir build -L unit`
#           scale        in-process, but its time comes from scale: Monte Carlo,
#                        seed sweeps, thousands of host runs on a fast clock
#           integration  runs the cybercue executable (CYBERCUE_BIN)
#           peer         talks to other processes over the network (in a namespace)
#   SLOW    has a test over ~5 s on this 2-core machine (label `slow`;
#           ctest -LE slow skips them)
#   SERIAL  its checks depend on wall-clock timing between processes (real
#           100 Hz hosts, sleeps in scripts, DDS discovery): runs alone
#           (RUN_SERIAL); under ctest -j on two cores such tests were seen to
#           miss their windows
#   COSTLY  ctest starts it first (COST), so a clean build folder, which has no
#           timing history, does not end on one long test while the other core idles
#   CLI     needs the cybercue executable built first
#   LONG    minutes long (a Monte Carlo of 1000 identifications): built and
#           registered only with -DCYBERCUE_LONG_TESTS=ON, never in the default
#           suite; run by hand, its result recorded in the docs
#   DEPS    the areas the test includes; it links exactly those (and what they
#           depend on), so a change in an area relinks only its tests
# Labels: the area and the kind (and `slow`). A *_test.cpp without its call is a
# configure error.
#
# Every test target compiles with the same flags, so one precompiled header
# serves them all: GoogleTest/gmock and the standard headers were ~3 s of a
# test's ~5.5 s compile (measured: a TU with only these includes, -O3), and
# Eigen/Dense, which most tests include through the areas' headers, another
# ~1.4 s of signal/lti_test's 13 s.
set(CYBERCUE_TEST_DEFINITIONS
  CYBERCUE_BIN="$<TARGET_FILE:cybercue>"
  CYBERCUE_VECTORS_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  CYBERCUE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  # SDL2's targets define _REENTRANT (a no-op for glibc); every test defines it,
  # so the one PCH stays valid for the tests that link SDL and those that don't.
  _REENTRANT)
set(CYBERCUE_TEST_LIBS cybercue::base Eigen3::Eigen GTest::gtest_main GTest::gmock Threads::Threads)
# An executable like the tests (a library would compile -fPIC where the tests
# compile -fPIE, and GCC refuses a PCH made with the other setting).
add_executable(cybercue_test_pch common/test_pch.cpp)
target_compile_features(cybercue_test_pch PRIVATE cxx_std_20)
target_include_directories(cybercue_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cybercue_test_pch PRIVATE ${CYBERCUE_TEST_LIBS})
target_compile_definitions(cybercue_test_pch PRIVATE ${CYBERCUE_TEST_DEFINITIONS})
target_precompile_headers(cybercue_test_pch PRIVATE
  <gtest/gtest.h> <gmock/gmock.h>
  <algorithm> <array> <chrono> <cmath> <complex> <cstdint> <cstdio> <cstdlib> <filesystem>
  <fstream> <functional> <map> <memory> <numeric> <optional> <set> <sstream> <string>
  <thread> <utility> <vector> <Eigen/Dense>)

set_property(GLOBAL PROPERTY CYBERCUE_TEST_TARGETS "")
function(cybercue_test name)
  cmake_parse_arguments(T "SLOW;SERIAL;COSTLY;CLI;LONG" "KIND" "DEPS" ${ARGN})
  get_filename_component(area ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(tgt ${area}_${name})
  if(T_LONG AND NOT CYBERCUE_LONG_TESTS)
    set_property(GLOBAL APPEND PROPERTY CYBERCUE_TEST_TARGETS ${tgt})  # declared, not built
    return()
  endif()
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  if(NOT EXISTS ${src})
    message(FATAL_ERROR "tests/${area}/CMakeLists.txt: cybercue_test(${name}): no ${name}.cpp")
  endif()
  if(NOT T_KIND MATCHES "^(unit|scale|integration|peer)$")
    message(FATAL_ERROR "tests/${area}/CMakeLists.txt: cybercue_test(${name}): KIND must be unit, scale, integration or peer, not '${T_KIND}'")
  endif()
  if(NOT T_DEPS)
    message(FATAL_ERROR "tests/${area}/CMakeLists.txt: cybercue_test(${name}): DEPS names no area (base for none)")
  endif()
  add_executable(${tgt} ${src})
  target_compile_features(${tgt} PRIVATE cxx_std_20)
  target_include_directories(${tgt} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  set(libs ${CYBERCUE_TEST_LIBS})
  foreach(d IN LISTS T_DEPS)
    if(NOT TARGET cybercue::${d})
      message(FATAL_ERROR "tests/${area}/CMakeLists.txt: cybercue_test(${name}): unknown area '${d}' in DEPS")
    endif()
    list(APPEND libs cybercue::${d})
  endforeach()
  target_link_libraries(${tgt} PRIVATE ${libs})
  target_compile_definitions(${tgt} PRIVATE ${CYBERCUE_TEST_DEFINITIONS})
  target_precompile_headers(${tgt} REUSE_FROM cybercue_test_pch)
  if(T_CLI)
    add_dependencies(${tgt} cybercue)
  endif()
  set(labels ${area} ${T_KIND})
  if(T_SLOW)
    list(APPEND labels slow)
  endif()
  set(props ENVIRONMENT "SKIP_DEFAULT_XML_FILE=1")
  if(T_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${tgt} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${tgt}." PROPERTIES ${props})
  # gtest_discover_tests flattens PROPERTIES into one list, which splits a
  # LABELS list; so the labels are set by a script ctest runs after the
  # discovered tests are defined (<target>_TESTS lists them).
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${tgt}_labels.cmake)
  set(cost 0)
  if(T_COSTLY)
    set(cost 100)
  endif()
  file(WRITE ${label_file} "foreach(t IN LISTS ${tgt}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels}\" COST ${cost})\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
  set_property(GLOBAL APPEND PROPERTY CYBERCUE_TEST_TARGETS ${tgt})
endfunction()

file(GLOB test_areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(a IN LISTS test_areas)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${a}/CMakeLists.txt)
    add_subdirectory(${a})
  endif()
endforeach()
# Every *_test.cpp has its call.
get_property(declared GLOBAL PROPERTY CYBERCUE_TEST_TARGETS)
file(GLOB_RECURSE TEST_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS TEST_SRCS)
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(area ${dir} NAME)
  if(NOT ${area}_${name} IN_LIST declared)
    message(FATAL_ERROR "tests/${area}/${name}.cpp: no cybercue_test(${name} KIND ... DEPS ...) in tests/${area}/CMakeLists.txt")
  endif()
endforeach()

# The include graph matches the declared area graph (src/CMakeLists.txt).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers.include_graph
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 --graph ${CMAKE_BINARY_DIR}/area_graph.txt --root ${PROJECT_SOURCE_DIR}
                 --doc ${PROJECT_SOURCE_DIR}/docs/architecture.md)
add_test(NAME layers.check_catches_bad_graphs
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py --self-test)
set_tests_properties(layers.include_graph layers.check_catches_bad_graphs PROPERTIES LABELS "unit;layers")

# scripts/compare_cueing.py's arithmetic (combined error against a published
# row, the equal-stroke bisection, the leg-violation count).
add_test(NAME scripts.compare_cueing_self_test
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/compare_cueing.py --self-test)
set_tests_properties(scripts.compare_cueing_self_test PROPERTIES LABELS "unit;mpc")

# The C++ sources are formatted as .clang-format says (clang-format 14), and
# the check fails on a file that is not (a generated one).
add_test(NAME format.clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
file(WRITE ${CMAKE_BINARY_DIR}/format_probe/unformatted.cpp "int  main( ){return 0;}\n")
add_test(NAME format.check_catches_unformatted
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh ${CMAKE_BINARY_DIR}/format_probe/unformatted.cpp)
set_tests_properties(format.check_catches_unformatted PROPERTIES WILL_FAIL TRUE)
set_tests_properties(format.clang_format format.check_catches_unformatted PROPERTIES LABELS "unit;format")

# Every value-parameterised test prints its parameter (a PrintTo beside the
# struct): gtest lists an unprintable one as "N-byte object <..>", pointer bytes
# included, and gtest_discover_tests copies that text into the ctest name, which
# then changes from build to build. Checks the tests built so far.
add_test(NAME tests.readable_param_names COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${CMAKE_BINARY_DIR} -N)
set_tests_properties(tests.readable_param_names PROPERTIES
                     FAIL_REGULAR_EXPRESSION "[0-9]+-byte object" LABELS "unit")

# dds_test drops packets with Fast DDS's own test transport.
target_link_libraries(transport_dds_test PRIVATE fastrtps)
