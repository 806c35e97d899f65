# The signal tests: one cybercue_test() per executable (tests/CMakeLists.txt says what
# KIND, the flags and DEPS mean).
cybercue_test(lti_test KIND unit DEPS signal)
cybercue_test(difference_test KIND unit DEPS signal)
