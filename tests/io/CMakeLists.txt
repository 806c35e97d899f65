# The io tests: one cybercue_test() per executable (tests/CMakeLists.txt says what
# KIND, the flags and DEPS mean).
cybercue_test(bad_input_test KIND integration CLI DEPS base)
cybercue_test(json_test KIND unit DEPS io)
cybercue_test(number_test KIND unit DEPS io)
cybercue_test(schema_test KIND unit DEPS io)
cybercue_test(text_test KIND unit DEPS io)
cybercue_test(loader_fuzz_regression_test KIND integration CLI DEPS config cueing experiment fidelity ident io pilot platform session stick transport washout)
