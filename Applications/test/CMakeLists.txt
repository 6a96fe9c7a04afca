foldfree_add_gtest_driver(Applications
  SOURCES ffDemoCommandGTest.cxx ffStagedOutputsGTest.cxx
  LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
if(FOLDFREE_MODULE_Registration)
  # The image subcommands in-process: outputs, reports, and every bad-input case of DESIGN.md.
  foldfree_add_gtest_driver(Applications NAME Warp
    SLOW "Colin27|StrictTest"
    SOURCES ffWarpCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
  foldfree_add_gtest_driver(Applications NAME PointsAndJacobian
    SOURCES ffTransformPointsCommandGTest.cxx ffJacobianCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
endif()
if(FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  # The picture test needs an X display.
  foldfree_add_gtest_driver(Applications NAME Isosurface NEEDS_DISPLAY
    SOURCES ffIsosurfaceCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
endif()
if(FOLDFREE_MODULE_Sparse AND FOLDFREE_MODULE_Registration)
  foldfree_add_gtest_driver(Applications NAME WarpVDB
    SOURCES ffWarpVDBCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
endif()
if(FOLDFREE_MODULE_Parameterization AND FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  # --render needs an X display.
  foldfree_add_gtest_driver(Applications NAME TexMap NEEDS_DISPLAY
    SOURCES ffTexMapCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
endif()
if(FOLDFREE_MODULE_ShapeDeformation AND FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  # deform2d in-process: an image, a mesh and a shape end to end, and the bad-input cases.
  foldfree_add_gtest_driver(Applications NAME Deform2D
    SOURCES ffDeform2DCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
  foldfree_add_gtest_driver(Applications NAME Magnify
    SOURCES ffMagnifyCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
endif()
# --qc-report of every command, opened in headless Chromium by Testing/QCReport/check-qc-report.py (the renders need an
# X display). Chromium is Debian's, installed by the install script; without it the tests fail and say so.
if(FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration AND FOLDFREE_MODULE_TetMesh
   AND FOLDFREE_MODULE_Parameterization AND FOLDFREE_MODULE_ShapeDeformation)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  find_program(FOLDFREE_CHROMIUM chromium)
  foldfree_add_gtest_driver(Applications NAME QCReport NEEDS_DISPLAY
    SOURCES ffQCReportGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
  target_compile_definitions(FoldFreeApplicationsQCReportGTestDriver PRIVATE
    FOLDFREE_CHROMIUM="${FOLDFREE_CHROMIUM}"
    FOLDFREE_PYTHON="${Python3_EXECUTABLE}"
    FOLDFREE_QC_CHECKER="${PROJECT_SOURCE_DIR}/Testing/QCReport/check-qc-report.py")
endif()
if(FOLDFREE_MODULE_TetMesh)
  foldfree_add_gtest_driver(Applications NAME TetWarp
    SOURCES ffTetWarpCommandGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
endif()
if(FOLDFREE_MODULE_MeshProcessing AND FOLDFREE_MODULE_Visualization AND FOLDFREE_MODULE_Registration)
  # partition, smooth and skinslide in-process on CGAL's hand.off, and the bad-input cases.
  foldfree_add_gtest_driver(Applications NAME MeshProcessing
    SOURCES ffMeshProcessingCommandsGTest.cxx
    LIBRARIES FoldFreeApplications nlohmann_json::nlohmann_json)
  # --png needs an X display.
  foldfree_add_gtest_driver(Applications NAME MeshProcessingPictures NEEDS_DISPLAY
    SOURCES ffMeshProcessingPicturesGTest.cxx
    LIBRARIES FoldFreeApplications)
endif()

# The installed command end to end, as the README runs it.
add_test(NAME foldfree.Version COMMAND foldfree --version)
set_tests_properties(foldfree.Version PROPERTIES PASS_REGULAR_EXPRESSION "^foldfree ${PROJECT_VERSION}" LABELS "Applications;e2e")
add_test(NAME foldfree.UnknownCommandIsAUsageError COMMAND foldfree frobnicate)
set_tests_properties(foldfree.UnknownCommandIsAUsageError PROPERTIES WILL_FAIL TRUE LABELS "Applications;e2e")
add_test(NAME foldfree.DemoOnBundledData COMMAND foldfree demo --quiet)
set_tests_properties(foldfree.DemoOnBundledData PROPERTIES
  PASS_REGULAR_EXPRESSION "converged after [0-9]+ iterations.* 0 folded"
  LABELS "Applications;e2e")
# Every instruction-set path of the RBF loops gives the same demo; unknown names are refused (FOLDFREE_INSTRUCTION_SET).
add_test(NAME foldfree.EveryInstructionSet
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-instruction-sets.sh $<TARGET_FILE:foldfree>)
set_tests_properties(foldfree.EveryInstructionSet PROPERTIES LABELS "Applications;e2e")
if(FOLDFREE_MODULE_Registration)
  # The README's main job, end to end: Colin27 from mricron-data, the bundled swap landmarks, every output.
  add_test(NAME foldfree.MainJobColin27
    COMMAND bash ${PROJECT_SOURCE_DIR}/Applications/Scripts/warp-colin27.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_BINARY_DIR}/Testing/Temporary/MainJobColin27)
  # It writes pictures through xvfb-run (see the script): one xvfb-run at a time.
  set_tests_properties(foldfree.MainJobColin27 PROPERTIES
    PASS_REGULAR_EXPRESSION "converged after [0-9]+ iterations.*folded voxels 0.*outputs in"
    LABELS "Applications;e2e;slow" RESOURCE_LOCK xvfb FIXTURES_SETUP MainJob)
  # The main job's page, as a user opens it: headless Chromium, no network, its figures equal report.json's.
  if(FOLDFREE_MODULE_Visualization)
    find_package(Python3 COMPONENTS Interpreter REQUIRED)
    find_program(FOLDFREE_CHROMIUM chromium)
    add_test(NAME foldfree.MainJobQCReport
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/Testing/QCReport/check-qc-report.py ${FOLDFREE_CHROMIUM}
              ${PROJECT_BINARY_DIR}/Testing/Temporary/MainJobColin27/report.html
              ${PROJECT_BINARY_DIR}/Testing/Temporary/MainJobColin27/report.json --expect good --min-images 99
              --screenshot ${PROJECT_BINARY_DIR}/Testing/Temporary/MainJobColin27/report-screenshot.png)
    set_tests_properties(foldfree.MainJobQCReport PROPERTIES
      FIXTURES_REQUIRED MainJob PASS_REGULAR_EXPRESSION "; 0 findings" LABELS "Applications;e2e;slow")
    # The checker itself must catch what it is there to catch: a page with a remote style sheet and picture.
    add_test(NAME foldfree.QCReportCheckerCatchesNetworkRequests
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/Testing/QCReport/check-qc-report.py ${FOLDFREE_CHROMIUM}
              ${PROJECT_SOURCE_DIR}/Testing/QCReport/remote-resources.html
              ${PROJECT_SOURCE_DIR}/Testing/QCReport/remote-resources.json --expect good)
    set_tests_properties(foldfree.QCReportCheckerCatchesNetworkRequests PROPERTIES
      PASS_REGULAR_EXPRESSION "the page made a network request: https://fonts.example.org/.*the page made a network request: http://images.example.org/landmark.png"
      LABELS "Applications;e2e")
  endif()
endif()

# Hostile input from outside the process (Testing/Probe): every case must exit 1 or 2, name the culprit and leave the
# folder as it was. It drives every subcommand, so it needs every module.
if(FOLDFREE_MODULE_Registration AND FOLDFREE_MODULE_TetMesh AND FOLDFREE_MODULE_MeshProcessing
   AND FOLDFREE_MODULE_ShapeDeformation AND FOLDFREE_MODULE_Parameterization AND FOLDFREE_MODULE_Visualization)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME foldfree.HostileInputProbe
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/Testing/Probe/hostile_input_probe.py $<TARGET_FILE:foldfree>
            ${PROJECT_BINARY_DIR}/Testing/Temporary/HostileInputProbe)
  set_tests_properties(foldfree.HostileInputProbe PROPERTIES
    PASS_REGULAR_EXPRESSION "[0-9]+ cases tried, [0-9]+ behaved, 0 did not" LABELS "Applications;e2e;slow")
endif()
