# The mpc tests: one cybercue_test() per executable (tests/CMakeLists.txt says what
# KIND, the flags and DEPS mean).
cybercue_test(mpc_test KIND unit DEPS config cueing mpc platform washout)
cybercue_test(oracle_cue_test KIND integration DEPS config cueing mpc platform washout)
cybercue_test(experiment_mpc_test KIND integration DEPS config experiment ident io mpc)
cybercue_test(omct_mpc_test KIND integration DEPS config cueing mpc platform washout)
cybercue_test(cabin_point_test KIND unit DEPS config cueing mpc washout)
