# The transport tests: one cybercue_test() per executable (tests/CMakeLists.txt says what
# KIND, the flags and DEPS mean).
cybercue_test(dds_security_test KIND peer SLOW SERIAL COSTLY CLI DEPS io transport)
cybercue_test(dds_test KIND peer SERIAL CLI DEPS transport)
cybercue_test(dds_motion_test KIND peer SERIAL DEPS transport)
cybercue_test(host_log_test KIND integration CLI DEPS transport)
cybercue_test(lcm_bus_test KIND unit DEPS transport)
cybercue_test(motion_source_test KIND unit DEPS transport)
# The codec tests reach transport's private codec headers (src/transport).
cybercue_test(lcm_codec_test KIND unit DEPS transport)
cybercue_test(dds_codec_test KIND unit DEPS transport)
target_include_directories(transport_lcm_codec_test PRIVATE ${PROJECT_SOURCE_DIR}/src/transport)
target_include_directories(transport_dds_codec_test PRIVATE ${PROJECT_SOURCE_DIR}/src/transport)
