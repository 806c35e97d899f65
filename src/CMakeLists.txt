# Libraries. Areas below are globbed so that each area owns its own files.
# Dependency direction: apps -> transport, rt, io -> task -> washout, platform,
# aircraft, pilot -> signal.  ident depends on signal and pilot only.

set(CYBERCUE_WARNINGS -Wall -Wextra -Wpedantic -Wno-deprecated-declarations)

function(cybercue_area_sources out)
  set(files)
  foreach(area IN LISTS ARGN)
    file(GLOB area_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
    list(APPEND files ${area_files})
  endforeach()
  set(${out} ${files} PARENT_SCOPE)
endfunction()

# --- core: everything the deterministic tick needs, plus config and run I/O ---
cybercue_area_sources(CORE_SRCS signal aircraft washout platform pilot task fidelity io)
add_library(cybercue_core ${CORE_SRCS})
add_library(cybercue::core ALIAS cybercue_core)
target_include_directories(cybercue_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(cybercue_core PUBLIC cxx_std_20)
target_compile_options(cybercue_core PRIVATE ${CYBERCUE_WARNINGS})
target_compile_definitions(cybercue_core PUBLIC
  CYBERCUE_SOURCE_CONFIG_DIR="${CYBERCUE_SOURCE_CONFIG_DIR}"
  CYBERCUE_VERSION="${PROJECT_VERSION}")
target_link_libraries(cybercue_core
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial
          SUNDIALS::sunnonlinsolfixedpoint)

# --- ident: offline identifier (NLopt) ---
cybercue_area_sources(IDENT_SRCS ident)
if(IDENT_SRCS)
  add_library(cybercue_ident ${IDENT_SRCS})
  add_library(cybercue::ident ALIAS cybercue_ident)
  target_compile_options(cybercue_ident PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_ident PUBLIC cybercue::core PRIVATE NLopt::nlopt)
endif()

# --- experiment: batch runs, statistics, report (needs ident) ---
cybercue_area_sources(EXPERIMENT_SRCS experiment)
if(EXPERIMENT_SRCS AND TARGET cybercue_ident)
  add_library(cybercue_experiment ${EXPERIMENT_SRCS})
  add_library(cybercue::experiment ALIAS cybercue_experiment)
  target_compile_options(cybercue_experiment PRIVATE ${CYBERCUE_WARNINGS})
  # No transport: .lcm host logs are read through ExperimentOptions::read_host_log,
  # which the cybercue command fills with transport::ReadHostLog.
  target_link_libraries(cybercue_experiment PUBLIC cybercue::core cybercue::ident Threads::Threads)
endif()

# --- rt: real-time loop, timing statistics, lock-free queue ---
cybercue_area_sources(RT_SRCS rt)
if(RT_SRCS)
  add_library(cybercue_rt ${RT_SRCS})
  add_library(cybercue::rt ALIAS cybercue_rt)
  target_compile_options(cybercue_rt PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_rt PUBLIC cybercue::core Threads::Threads)
endif()

# --- transport: the only code that knows about LCM and Fast DDS ---
cybercue_area_sources(TRANSPORT_SRCS transport)
if(TRANSPORT_SRCS)
  add_library(cybercue_transport ${TRANSPORT_SRCS})
  add_library(cybercue::transport ALIAS cybercue_transport)
  target_compile_options(cybercue_transport PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_transport
    PUBLIC cybercue::core cybercue_lcm_types cybercue_dds_types Threads::Threads)
endif()

# --- host: the real-time host loop and its one state machine (no process, no
#     flags: apps/cybercue/host.cpp only parses flags and wires transports) ---
cybercue_area_sources(HOST_SRCS host)
if(HOST_SRCS)
  add_library(cybercue_host ${HOST_SRCS})
  add_library(cybercue::host ALIAS cybercue_host)
  target_compile_options(cybercue_host PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_host PUBLIC cybercue::core cybercue::rt cybercue::transport Threads::Threads)
endif()

# --- session: the experiment operator's protocol, Latin square, manifest ---
cybercue_area_sources(SESSION_SRCS session)
if(SESSION_SRCS)
  add_library(cybercue_session ${SESSION_SRCS})
  add_library(cybercue::session ALIAS cybercue_session)
  target_compile_options(cybercue_session PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_session PUBLIC cybercue::core cybercue::host cybercue::transport cybercue_stick Threads::Threads)
endif()

# --- display: the pilot's compensatory display (Fig. 5), drawn with SDL2 ---
cybercue_area_sources(DISPLAY_SRCS display)
if(DISPLAY_SRCS)
  add_library(cybercue_display ${DISPLAY_SRCS})
  add_library(cybercue::display ALIAS cybercue_display)
  target_compile_options(cybercue_display PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_display PUBLIC cybercue::core SDL2::SDL2)
endif()

# --- stick: joystick profiles and the SDL2 device reader of the cockpit ---
cybercue_area_sources(STICK_SRCS stick)
if(STICK_SRCS)
  add_library(cybercue_stick ${STICK_SRCS})
  add_library(cybercue::stick ALIAS cybercue_stick)
  target_compile_options(cybercue_stick PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_stick PUBLIC cybercue::core cybercue::rt SDL2::SDL2 Threads::Threads)
endif()

# --- cueing: the simulator pilot's cue, the chain's linear response, OMCT ---
cybercue_area_sources(CUEING_SRCS cueing)
if(CUEING_SRCS)
  add_library(cybercue_cueing ${CUEING_SRCS})
  add_library(cybercue::cueing ALIAS cybercue_cueing)
  target_compile_options(cybercue_cueing PRIVATE ${CYBERCUE_WARNINGS})
  target_link_libraries(cybercue_cueing PUBLIC cybercue::core PRIVATE NLopt::nlopt Threads::Threads)
endif()
