# libFuzzer targets, one per loader (docs/hardening.md). Configured only with
# -DCYBERCUE_FUZZ=ON and clang (scripts/fuzz.sh): the top level then compiles
# every library with -fsanitize=fuzzer-no-link,address,undefined; the targets
# here add libFuzzer's main (-fsanitize=fuzzer). `cmake --build B --target
# cybercue_fuzzers` builds them all into B/fuzz/.
add_library(cybercue_fuzz_common STATIC fuzz_common.cpp)
target_compile_features(cybercue_fuzz_common PUBLIC cxx_std_20)
target_link_libraries(cybercue_fuzz_common PUBLIC cybercue::core)

file(GLOB FUZZ_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
set(fuzzers)
foreach(src IN LISTS FUZZ_SRCS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE cybercue_fuzz_common cybercue::core)
  foreach(lib cybercue_ident cybercue_experiment cybercue_rt cybercue_transport
                 cybercue_host cybercue_session cybercue_stick cybercue_cueing)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  list(APPEND fuzzers ${name})
endforeach()
add_custom_target(cybercue_fuzzers DEPENDS ${fuzzers})
