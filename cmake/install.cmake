# `cmake --install build --prefix PREFIX` installs:
#   PREFIX/bin/deconflict
#   PREFIX/lib/libdeconflict_*.a                 one static library per folder
#   PREFIX/lib/deconflict/deconflict_*.so        the modules: pagmo, ceres, nlopt, mpi (optimizers/plugins.hpp)
#   PREFIX/include/deconflict/core/...           the headers, included as in the tree: "core/scenario.hpp"
#   PREFIX/lib/cmake/deconflict/                 deconflictConfig.cmake and its version file
# find_package(deconflict) then gives
#   deconflict::deconflict  every library, C++20, the dependencies declared;
#   deconflict::plugin      the headers alone, for a plugin (a MODULE library
#                           that binds to the program loading it).
include(CMakePackageConfigHelpers)

set(DECONFLICT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/deconflict)
get_property(deconflict_libraries GLOBAL PROPERTY DECONFLICT_LIBRARIES)

add_library(deconflict_package INTERFACE)
set_target_properties(deconflict_package PROPERTIES EXPORT_NAME deconflict)
target_link_libraries(deconflict_package INTERFACE ${deconflict_libraries})
target_compile_features(deconflict_package INTERFACE cxx_std_20)
# A program or shared library built against the installed package finds the
# modules through its run path (the build tree's find them beside themselves).
target_link_options(deconflict_package INTERFACE
                    "$<INSTALL_INTERFACE:LINKER:-rpath,$<INSTALL_PREFIX>/${DECONFLICT_MODULE_DIR}>")
add_library(deconflict::deconflict ALIAS deconflict_package)

add_library(deconflict_plugin INTERFACE)
set_target_properties(deconflict_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(deconflict_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/deconflict>)
target_link_libraries(deconflict_plugin INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json TBB::tbb)
target_compile_features(deconflict_plugin INTERFACE cxx_std_20)
add_library(deconflict::plugin ALIAS deconflict_plugin)

foreach(lib ${deconflict_libraries})
  target_compile_features(${lib} PUBLIC cxx_std_20)
endforeach()

install(TARGETS ${deconflict_libraries} deconflict_package deconflict_plugin EXPORT deconflictTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS deconflict RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
get_property(deconflict_modules GLOBAL PROPERTY DECONFLICT_MODULES)
install(TARGETS ${deconflict_modules} LIBRARY DESTINATION ${DECONFLICT_MODULE_DIR})
foreach(folder core geo detectors generators problems seeders optimizers solver study)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/deconflict/${folder}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "mpi" EXCLUDE)
endforeach()
# `study report` and `plot` run these from beside the installed program.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/deconflict/scripts
        FILES_MATCHING PATTERN "*.py")

install(EXPORT deconflictTargets NAMESPACE deconflict:: DESTINATION ${DECONFLICT_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/deconflictConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/deconflictConfig.cmake INSTALL_DESTINATION ${DECONFLICT_CMAKE_DIR}
                              PATH_VARS DECONFLICT_MODULE_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/deconflictConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/deconflictConfig.cmake ${PROJECT_BINARY_DIR}/deconflictConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/geographiclib.cmake
        DESTINATION ${DECONFLICT_CMAKE_DIR})
