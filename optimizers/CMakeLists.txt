deconflict_library(optimizers DEPS deconflict_problems deconflict_seeders ${CMAKE_DL_LIBS})
# The outside libraries are private: each is included by one adapter .cpp only.
target_link_libraries(deconflict_optimizers PRIVATE NLopt::nlopt Ceres::ceres)
# Modules and plugins (optimizers/plugins.hpp) call back into the program
# that loads them: an executable linking this library exports its symbols.
target_link_options(deconflict_optimizers INTERFACE
                    $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:LINKER:--export-dynamic>)

# The pagmo2 adapter is a module, loaded when a pagmo:* optimizer is made:
# libpagmo's loading and static initialisation cost more than a small solve.
# It links no deconflict library (it binds to the loading program's) and
# exports only its entry points.
set(DECONFLICT_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/deconflict)
set(DECONFLICT_MODULE_DIR ${DECONFLICT_MODULE_DIR} PARENT_SCOPE)
add_library(deconflict_pagmo MODULE pagmo/adapter.cpp)
set_target_properties(deconflict_pagmo PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/${DECONFLICT_MODULE_DIR} CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(deconflict_pagmo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(deconflict_pagmo PRIVATE Pagmo::pagmo Eigen3::Eigen nlohmann_json::nlohmann_json TBB::tbb
                      deconflict_warnings)
add_dependencies(deconflict_optimizers deconflict_pagmo)

# Where the loader looks for modules: relative to the program (bin/ -> the
# module folder, the same in the build tree, whose programs sit one folder
# down), then the configured install folder and this build's.
file(RELATIVE_PATH module_reldir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${DECONFLICT_MODULE_DIR})
set_property(SOURCE plugins.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             DECONFLICT_MODULE_RELDIR="${module_reldir}"
             DECONFLICT_MODULE_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${DECONFLICT_MODULE_DIR}"
             DECONFLICT_MODULE_BUILD_DIR="${PROJECT_BINARY_DIR}/${DECONFLICT_MODULE_DIR}")
