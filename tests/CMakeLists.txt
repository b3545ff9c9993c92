# One executable per test file, so a change to one part rebuilds and runs
# only its own tests; ctest runs them all. Each links the innermost library
# it needs; test_cli_* files also need the built CLI.
include(GoogleTest)
set(test_links_core deconflict_core)
set(test_links_json_io deconflict_core)
set(test_links_cost deconflict_core)
set(test_links_detectors deconflict_detectors)
set(test_links_cell_table deconflict_generators)
set(test_links_generators deconflict_generators)
set(test_links_seeders deconflict_generators deconflict_seeders)
set(test_links_problems deconflict_problems)
set(test_links_separation deconflict_generators)
set(test_links_urban deconflict_generators)
set(test_links_geojson deconflict_geo deconflict_generators)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# test_study_mpi starts `mpirun -n 2`: only in a build with MPI, and not under
# the sanitizers: there LeakSanitizer fails even a bare MPI_Init + MPI_Finalize
# (Open MPI 4.1 leaves allocations of libmpi, libopen-pal and of plugins it
# has unloaded by then, whose frames LSan cannot even name, so no suppression
# file could match them). The normal build runs it.
if(NOT DECONFLICT_WITH_MPI OR DECONFLICT_SANITIZE)
  list(FILTER test_sources EXCLUDE REGEX "/test_study_mpi\\.cpp$")
endif()
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "^test_" "" part ${name})
  if(DEFINED test_links_${part})
    set(links ${test_links_${part}})
  else()
    set(links deconflict_generators deconflict_solver)
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${links} GTest::gtest_main deconflict_warnings)
  target_compile_definitions(${name} PRIVATE DECONFLICT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name MATCHES "^test_cli")
    add_dependencies(${name} deconflict)
    target_compile_definitions(${name} PRIVATE DECONFLICT_CLI="$<TARGET_FILE:deconflict>")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# The Python tools (scripts/deconflict_tools) run as `python3 -m
# deconflict_tools.NAME` with the package's folder on the path, and so do the
# tests that import them.
set(python_tools_env PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts PYTHONDONTWRITEBYTECODE=1)

# The fuzzing harness, bounded for the suite: a seeded mutation run of the
# scenario, solution and study readers through the CLI (deconflict_tools.fuzz
# says what it checks). A longer run, from the source tree:
# PYTHONPATH=scripts python3 -m deconflict_tools.fuzz build OUT --cases 10000.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  # Under the sanitizers every process starts and runs several times slower.
  set(fuzz_slack 1.0)
  if(DECONFLICT_SANITIZE)
    set(fuzz_slack 8.0)
  endif()
  add_test(NAME fuzz_readers
           COMMAND ${Python3_EXECUTABLE} -m deconflict_tools.fuzz ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz --cases 300 --seconds 50 --seed 7 --process-slack ${fuzz_slack})
  set_tests_properties(fuzz_readers PROPERTIES TIMEOUT 400 ENVIRONMENT "${python_tools_env}")
endif()

# The statistics of the study report (deconflict_tools.comparison: scipy,
# statsmodels) on cases with known answers.
if(EXISTS /usr/bin/python3)
  add_test(NAME comparison_statistics COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_comparison.py)
  set_tests_properties(comparison_statistics PROPERTIES ENVIRONMENT "${python_tools_env}")
endif()

# docs/ARCHITECTURE.md's "uses" column against the folders' #include lines.
if(EXISTS /usr/bin/python3)
  add_test(NAME architecture_table
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_architecture.py ${PROJECT_SOURCE_DIR})
endif()

# The best-known table's solution files, checked with code apart from the
# library (an all-pairs exact test and the cost recomputed in Python), one
# test per family so that they share the cores.
if(EXISTS /usr/bin/python3)
  foreach(family random random-dense loops circle sphere crossing grid head-on)
    add_test(NAME best_known_files_${family}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_best_known.py $<TARGET_FILE:deconflict>
                     ${PROJECT_SOURCE_DIR}/bench/suite/deconflict-v1-best.json
                     ${CMAKE_CURRENT_BINARY_DIR}/best-known/${family} --family ${family})
    set_tests_properties(best_known_files_${family} PROPERTIES ENVIRONMENT "${python_tools_env}")
  endforeach()
endif()

# The page of `deconflict view` in headless Chromium: no script error, the
# animation advances, a screenshot matches tests/data/view/reference.png.
# Skipped (exit 77) where /usr/bin/chromium is not installed.
if(EXISTS /usr/bin/python3)
  add_test(NAME view_browser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_view_browser.py $<TARGET_FILE:deconflict>
                   ${CMAKE_CURRENT_BINARY_DIR}/view)
  set_tests_properties(view_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 ENVIRONMENT "${python_tools_env}")
endif()
if(EXISTS /usr/bin/python3)
  add_test(NAME report_browser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_browser.py $<TARGET_FILE:deconflict>
                   ${CMAKE_CURRENT_BINARY_DIR}/report-html)
  set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 ENVIRONMENT "${python_tools_env}")
endif()

# The external example's plugin, built here for test_cli: loaded by the CLI,
# it registers the optimizer "compass".
add_library(compass_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/external/plugin.cpp)
set_target_properties(compass_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(compass_plugin PRIVATE deconflict::plugin deconflict_warnings)
add_dependencies(test_cli compass_plugin)
target_compile_definitions(test_cli PRIVATE DECONFLICT_TEST_PLUGIN="$<TARGET_FILE:compass_plugin>"
                           DECONFLICT_PAGMO_MODULE="$<TARGET_FILE:deconflict_pagmo>")

# The installed package from outside (tests/external_package.cmake): install
# into a fresh prefix, build examples/external against it, run it and its
# plugin. Not in the sanitizer build: its installed libraries are compiled
# with -fsanitize, so the outside project would have to be built with the
# same flags and runtime; the install rules are the same in both builds.
if(NOT DECONFLICT_SANITIZE)
  add_test(NAME external_package
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/external-package -DCONFIG=$<CONFIG>
                   "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}" -P ${CMAKE_CURRENT_SOURCE_DIR}/external_package.cmake)
  set_tests_properties(external_package PROPERTIES TIMEOUT 600)
endif()

# The in-tree path of docs/ADDING_AN_OPTIMIZER.md as written, on a copy of
# the source tree (tests/in_tree_guide.py); not in the sanitizer build, for
# the reason above.
if(NOT DECONFLICT_SANITIZE AND EXISTS /usr/bin/python3)
  add_test(NAME in_tree_guide
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/in_tree_guide.py ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/in-tree-guide "${CMAKE_CXX_COMPILER_LAUNCHER}")
  set_tests_properties(in_tree_guide PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
