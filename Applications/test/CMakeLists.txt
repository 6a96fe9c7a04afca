foldfree_add_gtest_driver(Applications
  SOURCES ffDemoCommandGTest.cxx
  LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)

# The installed command end to end, as the README runs it.
add_test(NAME foldfree.Version COMMAND foldfree --version)
set_tests_properties(foldfree.Version PROPERTIES PASS_REGULAR_EXPRESSION "^foldfree ${PROJECT_VERSION}" LABELS "Applications;e2e")
add_test(NAME foldfree.UnknownCommandIsAUsageError COMMAND foldfree frobnicate)
set_tests_properties(foldfree.UnknownCommandIsAUsageError PROPERTIES WILL_FAIL TRUE LABELS "Applications;e2e")
add_test(NAME foldfree.DemoOnBundledData COMMAND foldfree demo --quiet)
set_tests_properties(foldfree.DemoOnBundledData PROPERTIES
  PASS_REGULAR_EXPRESSION "converged after [0-9]+ iterations.* 0 folded"
  LABELS "Applications;e2e")
