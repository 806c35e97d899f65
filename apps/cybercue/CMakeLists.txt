# One executable, one file per subcommand. Subcommands register themselves
# (see command.h), so adding a file here is all a new subcommand needs.
file(GLOB APP_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cybercue ${APP_SRCS})
target_compile_features(cybercue PRIVATE cxx_std_20)
target_compile_options(cybercue PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(cybercue PRIVATE cybercue::core CLI11::CLI11 Threads::Threads)
foreach(lib cybercue_ident cybercue_experiment cybercue_rt cybercue_transport
                 cybercue_host cybercue_session cybercue_display cybercue_stick cybercue_cueing)
  if(TARGET ${lib})
    target_link_libraries(cybercue PRIVATE ${lib})
    string(TOUPPER ${lib} LIBU)
    target_compile_definitions(cybercue PRIVATE HAVE_${LIBU}=1)
  endif()
endforeach()
