# FoldFreeRegistration: see module.cmake. The ITK classes are templates in include/ (.h + .hxx); the library holds
# checked image file IO (ffImageFileIO.cxx) and the reading of ITK transforms, fields, transformix and ANTs point files
# (ffTransformInput.cxx). The landmark files, the JSON transform file and the map's flat FixedParameters encoding are
# Core's: an Eigen-only user reads them without ITK, and the fuzzers (clang, which Debian's ITK headers refuse) reach
# them without an ITK translation unit.
add_library(FoldFreeRegistration
  src/ffImageFileIO.cxx
  src/ffTransformInput.cxx)
add_library(FoldFree::Registration ALIAS FoldFreeRegistration)
target_include_directories(FoldFreeRegistration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeRegistration
  PUBLIC FoldFree::Core ${ITK_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json)
# Debian's ITK bundles Eigen 3.3.9 in the namespace Eigen, unmangled; itkTransform.h pulls it in through
# itkSymmetricEigenAnalysis.h, and mixed with the system Eigen 3.4 that Core uses it does not compile (and would
# break the one-definition rule if it did). ITK_USE_SYSTEM_EIGEN makes ITK's headers include the system Eigen, so
# every translation unit sees one Eigen; ITK's compiled libraries do not expose Eigen types.
target_compile_definitions(FoldFreeRegistration PUBLIC ITK_USE_SYSTEM_EIGEN)
# ITK's image and transform IO factories for whoever links this target from the build tree (a project that pulls
# FoldFree in with add_subdirectory need not include ITK's use file): the register-manager headers UseITK generated in
# FoldFree's binary folder, and the definition that makes ITK's readers include them. An installed FoldFree's
# FoldFreeConfig.cmake includes the use file in the consumer's folder instead.
target_compile_definitions(FoldFreeRegistration INTERFACE $<BUILD_INTERFACE:ITK_IO_FACTORY_REGISTER_MANAGER>)
target_include_directories(FoldFreeRegistration INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/ITKFactoryRegistration>)
foldfree_target_defaults(FoldFreeRegistration)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
