deconflict_library(optimizers DEPS deconflict_problems deconflict_seeders ${CMAKE_DL_LIBS})
# Modules and plugins (optimizers/plugins.hpp) call back into the program
# that loads them: an executable linking this library exports its symbols.
target_link_options(deconflict_optimizers INTERFACE
                    $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:LINKER:--export-dynamic>)

# The adapters of pagmo2, Ceres and NLopt are modules, loaded when a pagmo:*
# optimizer, a ceres stage or an nlopt:* optimizer is made: loading and
# initialising libpagmo, or libceres and its dependencies (glog, gflags,
# SuiteSparse, LAPACK, BLAS), cost more than a small solve, and even
# libnlopt would be loaded and relocated at every start
# (docs/benchmarks/pipeline.md, "Process start"). Each outside library has a
# folder of its own: adapter.hpp (the optimizers' interface), catalog.cpp
# (their entries, in this library), internal.hpp (what the catalogue and the
# module share), module.cpp (the module) and a CMakeLists.txt that adds
# them.
set(DECONFLICT_MODULE_LIBS Eigen3::Eigen nlohmann_json::nlohmann_json TBB::tbb)
add_subdirectory(ceres)
add_subdirectory(nlopt)
add_subdirectory(pagmo)

# Where the loader looks for modules: relative to the program (bin/ -> the
# module folder, the same in the build tree, whose programs sit one folder
# down), then the configured install folder and this build's.
file(RELATIVE_PATH module_reldir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${DECONFLICT_MODULE_DIR})
set_property(SOURCE plugins.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             DECONFLICT_MODULE_RELDIR="${module_reldir}"
             DECONFLICT_MODULE_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${DECONFLICT_MODULE_DIR}"
             DECONFLICT_MODULE_BUILD_DIR="${PROJECT_BINARY_DIR}/${DECONFLICT_MODULE_DIR}")
