# The installed tree as a user meets it (label `slow`; `ctest -LE slow` skips them):
# - Install.Examples: `cmake --install` into a fresh prefix, then every project under Examples/ configured with only
#   -DCMAKE_PREFIX_PATH=<prefix>, built and run (an ITK pipeline on Colin27, a VTK label-surface inspection of the
#   warped AAL atlas, a Core-only solve).
# - Install.DebianPackage: `cpack -G DEB`, the packages' Depends checked, and as root `dpkg -i`, /usr/bin/foldfree
#   run, the Core example built against /usr, the packages removed again.
# Both need every module the examples use and the command.
if(FOLDFREE_MODULE_Registration AND FOLDFREE_MODULE_Visualization AND FOLDFREE_BUILD_APPLICATIONS)
  add_test(NAME Install.Examples
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples-against-install.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_BINARY_DIR}/Testing/Temporary/InstallExamples)
  set_tests_properties(Install.Examples PROPERTIES LABELS "Install;slow" TIMEOUT 1200
    PASS_REGULAR_EXPRESSION "every example built against")
  add_test(NAME Install.DebianPackage
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/debian-package.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_BINARY_DIR}/Testing/Temporary/DebianPackage)
  # dpkg holds a system-wide lock, and the package test must not race the install test's prefix.
  set_tests_properties(Install.DebianPackage PROPERTIES LABELS "Install;slow" TIMEOUT 1200 RUN_SERIAL TRUE
    PASS_REGULAR_EXPRESSION "debian-package: ")
endif()
if(FOLDFREE_MODULE_Registration)
  # Configure only (seconds): what a parent project gets from add_subdirectory.
  add_test(NAME Install.AddSubdirectory
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/add-subdirectory.sh ${PROJECT_BINARY_DIR}/Testing/Temporary/AddSubdirectory)
  set_tests_properties(Install.AddSubdirectory PROPERTIES LABELS Install TIMEOUT 600
    PASS_REGULAR_EXPRESSION "add-subdirectory: libraries and command only")
endif()
