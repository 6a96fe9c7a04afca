# Install and package: FoldFreeConfig.cmake + version file for find_package(FoldFree), the bundled data, and
# `cpack -G DEB` (two Debian packages: foldfree, the command and its data; libfoldfree-dev, headers, libraries and
# the CMake package, depending on the -dev packages of what the installed modules use).
include(CMakePackageConfigHelpers)

get_property(FOLDFREE_INSTALLED_MODULE_TABLE GLOBAL PROPERTY FOLDFREE_INSTALLED_MODULE_TABLE)
get_property(FOLDFREE_ITK_COMPONENT_LIST GLOBAL PROPERTY FOLDFREE_COMPONENTS_ITK)
get_property(FOLDFREE_VTK_COMPONENT_LIST GLOBAL PROPERTY FOLDFREE_COMPONENTS_VTK)
list(REMOVE_DUPLICATES FOLDFREE_ITK_COMPONENT_LIST)
list(REMOVE_DUPLICATES FOLDFREE_VTK_COMPONENT_LIST)
if(BUILD_SHARED_LIBS)
  set(BUILD_SHARED_LIBS_VALUE TRUE)
else()
  set(BUILD_SHARED_LIBS_VALUE FALSE)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/FoldFreeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/FoldFreeConfig.cmake
  INSTALL_DESTINATION ${FOLDFREE_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR FOLDFREE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/FoldFreeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/FoldFreeConfig.cmake ${PROJECT_BINARY_DIR}/FoldFreeConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/Modules/FoldFreeFindExternal.cmake
  DESTINATION ${FOLDFREE_INSTALL_CMAKEDIR} COMPONENT Development)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/Data/ DESTINATION ${FOLDFREE_INSTALL_DATADIR} COMPONENT Runtime)
install(FILES ${PROJECT_SOURCE_DIR}/Documentation/foldfree-report.schema.json
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/foldfree COMPONENT Runtime)

# Debian packages. The command's Depends come from dpkg-shlibdeps (the shared libraries it links: ITK, VTK, TBB,
# OpenVDB...); the development package's from the -dev packages of the installed modules' external dependencies.
set(CPACK_PACKAGE_NAME foldfree)
set(CPACK_PACKAGE_VENDOR "FoldFree developers")
set(CPACK_PACKAGE_CONTACT "FoldFree developers <foldfree@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL Runtime Development)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME foldfree)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "foldover-free landmark deformation: the foldfree command
 Warps volumes, tetrahedral meshes and surfaces onto landmarks without folding (det J > 0 everywhere).")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME libfoldfree-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVELOPMENT_DESCRIPTION "foldover-free landmark deformation: headers, libraries, CMake package
 find_package(FoldFree) with imported targets FoldFree::<Module>.")
set(foldfreeDevDepends "foldfree (= ${PROJECT_VERSION})" "cmake (>= 3.18)")
set(FOLDFREE_EXTERNAL_PACKAGE_ZLIB zlib1g-dev)
set(FOLDFREE_EXTERNAL_PACKAGE_X11 libx11-dev)
set(foldfreeExternals ZLIB)
foreach(module IN LISTS FOLDFREE_ENABLED_MODULES)
  get_property(external GLOBAL PROPERTY FOLDFREE_MODULE_${module}_EXTERNAL)
  list(APPEND foldfreeExternals ${external})
  if(module STREQUAL "Visualization")
    list(APPEND foldfreeExternals X11)
  endif()
endforeach()
list(REMOVE_DUPLICATES foldfreeExternals)
foreach(external IN LISTS foldfreeExternals)
  string(REPLACE " " ";" packages "${FOLDFREE_EXTERNAL_PACKAGE_${external}}")
  list(APPEND foldfreeDevDepends ${packages})
endforeach()
list(REMOVE_DUPLICATES foldfreeDevDepends)
string(REPLACE ";" ", " CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS "${foldfreeDevDepends}")
