# One executable, one file per subcommand. Subcommands register themselves
# (see command.h), so adding a file here is all a new subcommand needs.
file(GLOB APP_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cybercue ${APP_SRCS})
target_compile_features(cybercue PRIVATE cxx_std_20)
target_compile_options(cybercue PRIVATE -Wall -Wextra -Wpedantic)
set(CYBERCUE_APP_AREAS config cueing display drivers exchange experiment fidelity host ident io mpc pilot platform
    rt session stick task transport washout)
foreach(area IN LISTS CYBERCUE_APP_AREAS)
  target_link_libraries(cybercue PRIVATE cybercue::${area})
  string(TOUPPER cybercue_${area} AREA_U)
  target_compile_definitions(cybercue PRIVATE HAVE_${AREA_U}=1)
endforeach()
target_link_libraries(cybercue PRIVATE CLI11::CLI11 Threads::Threads)
# CLI11 alone is ~7 s of each subcommand file's compile (measured: a TU with
# only <CLI/CLI.hpp>, -O3); parsed once here instead of 17 times.
target_precompile_headers(cybercue PRIVATE <CLI/CLI.hpp> <cmath> <cstdio> <cstdlib> <filesystem>
  <functional> <memory> <string> <vector>)
if(CYBERCUE_UNITY_BUILD)
  set_target_properties(cybercue PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
cybercue_declare_area(apps ${CYBERCUE_APP_AREAS})
