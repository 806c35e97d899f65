# The host tests: one cybercue_test() per executable (tests/CMakeLists.txt says what
# KIND, the flags and DEPS mean).
cybercue_test(host_loop_test KIND scale SLOW SERIAL COSTLY DEPS config host mpc platform rt task transport)
cybercue_test(host_peers_test KIND peer SERIAL CLI DEPS io transport)
cybercue_test(host_test KIND integration SLOW SERIAL COSTLY CLI DEPS transport)
cybercue_test(tick_alloc_test KIND unit DEPS config host mpc transport)
cybercue_test(tick_rules_test KIND unit DEPS config host platform task)
cybercue_test(host_motion_test KIND integration SERIAL CLI DEPS transport)
cybercue_test(host_jsbsim_test KIND peer SLOW SERIAL CLI DEPS transport)
cybercue_test(host_platform_test KIND peer SLOW SERIAL CLI DEPS config drivers host io transport)
