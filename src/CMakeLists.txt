# Libraries: one target per area (src/<area>/*.cpp, include/cybercue/<area>/),
# each declaring the areas it depends on. The declared graph is written to
# ${CMAKE_BINARY_DIR}/area_graph.txt, and the ctest `layers.include_graph`
# (scripts/check_layers.py) fails on any `#include "cybercue/<area>/..."`
# that is not a declared edge, and on any cycle. docs/architecture.md draws it.
#
#   base        error.h, units.h (header-only; every area may use it)
#   model and step code (no yaml-cpp, no files):
#     signal    <- base
#     aircraft  <- signal                    (SUNDIALS, private)
#     washout   <- signal
#     platform  <- washout signal
#     task      <- aircraft platform washout signal
#     pilot     <- task washout signal
#     fidelity  <- washout
#   files and configuration on top of it:
#     io        <- task                      (yaml-cpp, CSV, run files)
#     config    <- io task pilot platform washout fidelity aircraft signal
#     exchange  <- io                        (libmatio, libhdf5: .mat and HDF5 runs)
#   the rest: see each cybercue_area() call below.

set(CYBERCUE_WARNINGS -Wall -Wextra -Wpedantic -Wno-deprecated-declarations)
set_property(GLOBAL PROPERTY CYBERCUE_AREA_GRAPH "")

# cybercue_area(<area> [DEPS <area>...] [PUBLIC_LIBS <lib>...] [PRIVATE_LIBS <lib>...])
# defines cybercue_<area> (alias cybercue::<area>) from src/<area>/*.cpp.
function(cybercue_area area)
  cmake_parse_arguments(A "" "" "DEPS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  set(tgt cybercue_${area})
  add_library(${tgt} ${srcs})
  add_library(cybercue::${area} ALIAS ${tgt})
  # Installed and exported as cybercue::<area> (cmake/install.cmake).
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${area})
  set_property(GLOBAL APPEND PROPERTY CYBERCUE_AREA_LIBS ${tgt})
  target_compile_options(${tgt} PRIVATE ${CYBERCUE_WARNINGS})
  if(CYBERCUE_UNITY_BUILD)
    set_target_properties(${tgt} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  set(dep_targets cybercue::base)
  foreach(d IN LISTS A_DEPS)
    list(APPEND dep_targets cybercue::${d})
  endforeach()
  target_link_libraries(${tgt} PUBLIC ${dep_targets} ${A_PUBLIC_LIBS} PRIVATE ${A_PRIVATE_LIBS})
  cybercue_declare_area(${area} ${A_DEPS})
endfunction()

# Records <area> -> <deps> in the declared graph (also for apps/ and python/).
function(cybercue_declare_area area)
  list(JOIN ARGN "," deps)
  set_property(GLOBAL APPEND PROPERTY CYBERCUE_AREA_GRAPH "${area}:${deps}")
endfunction()

# --- base: header-only (error, units, JSON writer) ---
add_library(cybercue_base INTERFACE)
add_library(cybercue::base ALIAS cybercue_base)
target_include_directories(cybercue_base INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(cybercue_base PROPERTIES EXPORT_NAME base)
target_compile_features(cybercue_base INTERFACE cxx_std_20)
target_compile_definitions(cybercue_base INTERFACE
  CYBERCUE_SOURCE_CONFIG_DIR="${CYBERCUE_SOURCE_CONFIG_DIR}"
  CYBERCUE_VERSION="${PROJECT_VERSION}")
cybercue_declare_area(base)

# --- model and step code: the deterministic tick ---
cybercue_area(signal PUBLIC_LIBS Eigen3::Eigen)
cybercue_area(aircraft DEPS signal
  PRIVATE_LIBS SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial
               SUNDIALS::sunnonlinsolfixedpoint)
cybercue_area(washout DEPS signal)
cybercue_area(platform DEPS washout signal)
cybercue_area(task DEPS aircraft platform washout signal)
cybercue_area(pilot DEPS task washout signal)
cybercue_area(fidelity DEPS washout)

# --- files and configuration ---
cybercue_area(io DEPS task PUBLIC_LIBS yaml-cpp)
cybercue_area(config DEPS io task pilot platform washout fidelity aircraft signal)

# --- MATLAB .mat and HDF5 import/export of runs and results ---
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
cybercue_area(exchange DEPS io PRIVATE_LIBS PkgConfig::MATIO PkgConfig::HDF5)

# Everything the tick and its configuration need (what "core" meant before
# the split; apps, tests and benches link it).
add_library(cybercue_core INTERFACE)
add_library(cybercue::core ALIAS cybercue_core)
target_link_libraries(cybercue_core INTERFACE cybercue::config)
set_target_properties(cybercue_core PROPERTIES EXPORT_NAME core)

# --- offline identification (NLopt) ---
cybercue_area(ident DEPS config io pilot signal task PRIVATE_LIBS NLopt::nlopt)

# --- real-time primitives: loop, timing statistics, lock-free queue ---
cybercue_area(rt DEPS io task PUBLIC_LIBS Threads::Threads)

# --- transport: the only code that knows about LCM and Fast DDS ---
cybercue_area(transport DEPS io task
  PUBLIC_LIBS cybercue_lcm_types cybercue_dds_types Threads::Threads)

# --- batch runs, statistics, report ---
# (no transport: .lcm host logs are read through ExperimentOptions::read_host_log,
# which the cybercue command fills with transport::ReadHostLog)
cybercue_area(experiment DEPS config fidelity ident io pilot task washout
  PUBLIC_LIBS Threads::Threads)

# --- the simulator pilot's cue, the chain's linear response, OMCT ---
cybercue_area(cueing DEPS config fidelity io pilot platform signal task washout
  PRIVATE_LIBS NLopt::nlopt Threads::Threads)

# --- mpc: the model-predictive cueing block, a chain stage (`type: mpc`)
# built through the chain loader's type registry; ProxQP (header-only) is a
# private include, so it reaches no other area nor the installed package ---
cybercue_area(mpc DEPS config cueing io platform signal washout)
target_include_directories(cybercue_mpc SYSTEM PRIVATE ${CYBERCUE_PROXSUITE_INCLUDE_DIR})

# --- the real-time host loop and its one state machine ---
cybercue_area(host DEPS config cueing drivers io pilot platform rt task transport washout
  PUBLIC_LIBS Threads::Threads)

# --- drivers: platform outputs (Moog 6DOF2000E Ethernet, serial/UDP rig
# templates) and the emulated base the tests drive ---
cybercue_area(drivers DEPS config io platform rt washout PUBLIC_LIBS Threads::Threads)
# <asm/termbits.h> (termios2, any baud rate) clashes with <termios.h>, which
# the other serial files include: this file stays out of the unity batch.
set_source_files_properties(drivers/serial_baud.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# --- stick: joystick profiles and the SDL2 device reader of the cockpit ---
cybercue_area(stick DEPS io rt transport PUBLIC_LIBS SDL2::SDL2 Threads::Threads)

# --- session: the experiment operator's protocol, Latin square, manifest ---
cybercue_area(session DEPS config host ident io pilot platform rt stick transport
  PUBLIC_LIBS Threads::Threads)

# --- display: the pilot's compensatory display (Fig. 5), drawn with SDL2 ---
cybercue_area(display DEPS rt transport PUBLIC_LIBS SDL2::SDL2)
