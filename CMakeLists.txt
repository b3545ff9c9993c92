cmake_minimum_required(VERSION 3.20)
project(deconflict VERSION 0.1.0 LANGUAGES CXX)

# Release by default: every figure in docs/ is measured on a Release build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Position-independent code throughout, so the static libraries link into
# shared objects too (the Python module, a user's plugin or library).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

option(DECONFLICT_WERROR "Treat warnings as errors (on in CI)" OFF)
option(DECONFLICT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(DECONFLICT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DECONFLICT_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(DECONFLICT_PYTHON "Build the Python module (python/) when Python 3 and pybind11 are found" ON)
option(DECONFLICT_MPI "Use MPI when found: `mpirun -n P deconflict study run` spreads the runs over the ranks" ON)

# Every dependency is settled here once, even those only later parts use.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Pagmo REQUIRED)
# GeographicLib (Debian's libgeographiclib-dev) converts WGS84 positions to
# a local tangent plane for the GeoJSON files (geo/). Its package has no
# CMake config file, so the imported target is made here (and in
# cmake/deconflictConfig.cmake.in, for the installed package).
include(cmake/geographiclib.cmake)
if(DECONFLICT_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(DECONFLICT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
# Optional: MPI (Debian's libopenmpi-dev) for `study run` under mpirun. Only
# study/mpi.cpp includes <mpi.h>; without MPI it compiles as a world of one.
set(DECONFLICT_WITH_MPI OFF)
if(DECONFLICT_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(DECONFLICT_WITH_MPI ON)
  endif()
endif()
if(DECONFLICT_WITH_MPI)
  message(STATUS "deconflict: MPI on (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE}): study run uses mpirun's ranks")
elseif(DECONFLICT_MPI)
  message(STATUS "deconflict: MPI off (not found; Debian: libopenmpi-dev)")
else()
  message(STATUS "deconflict: MPI off (DECONFLICT_MPI=OFF)")
endif()

add_library(deconflict_warnings INTERFACE)
target_compile_options(deconflict_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${DECONFLICT_WERROR}>:-Werror>)
if(DECONFLICT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's 16-byte malloc alignment under ASan and pads
  # its allocations by hand; Debian's libpagmo and libceres were built without
  # ASan and allocate plainly, so an Eigen vector allocated in the library and
  # freed in our code (pagmo::cmaes's members) would be freed wrongly. Keep
  # the library's convention: it is exact on x86-64 glibc.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# One library per folder; dependencies point inward (see docs/ARCHITECTURE.md).
function(deconflict_library name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(sources)
    add_library(deconflict_${name} STATIC ${sources})
    target_include_directories(deconflict_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/deconflict>)
    target_link_libraries(deconflict_${name} PUBLIC ${ARG_DEPS} PRIVATE $<BUILD_INTERFACE:deconflict_warnings>)
    # PIC code would otherwise let every global function be interposed,
    # which stops GCC inlining and cloning them.
    target_compile_options(deconflict_${name} PRIVATE -fno-semantic-interposition)
  else()  # a folder of headers only
    add_library(deconflict_${name} INTERFACE)
    target_include_directories(deconflict_${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/deconflict>)
    target_link_libraries(deconflict_${name} INTERFACE ${ARG_DEPS})
  endif()
  set_property(GLOBAL APPEND PROPERTY DECONFLICT_LIBRARIES deconflict_${name})
endfunction()

# A module (optimizers/plugins.hpp): the adapter of a heavy outside library
# as deconflict_NAME.so, loaded only when it is needed, so that a program
# that never needs it never loads that library. It links no deconflict
# library (it binds to the loading program's) and exports only its entry
# points; it is built into this build's module folder and installed.
set(DECONFLICT_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/deconflict)
function(deconflict_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(deconflict_${name} MODULE ${ARG_SOURCES})
  set_target_properties(deconflict_${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/${DECONFLICT_MODULE_DIR} CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(deconflict_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(deconflict_${name} PRIVATE ${ARG_LIBS} deconflict_warnings)
  set_property(GLOBAL APPEND PROPERTY DECONFLICT_MODULES deconflict_${name})
endfunction()

add_subdirectory(core)
add_subdirectory(geo)
add_subdirectory(detectors)
add_subdirectory(generators)
add_subdirectory(problems)
add_subdirectory(seeders)
add_subdirectory(optimizers)
add_subdirectory(solver)
add_subdirectory(study)
add_subdirectory(cli)
add_subdirectory(apps)
# The installed package: libraries, headers, the CLI, the modules and
# deconflictConfig.cmake (find_package(deconflict) -> deconflict::deconflict).
include(cmake/install.cmake)

if(DECONFLICT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DECONFLICT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(python)
