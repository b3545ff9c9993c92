# The installed package from outside, as a user meets it (cmake -P, run by
# ctest as test external_package): install this build into a fresh prefix,
# configure and build examples/external against that prefix alone, run the
# program (an optimizer registered at run time, solved by name, in a chain
# and in a study; pagmo from the installed module), and load its plugin into
# the installed CLI (list --json, solve --optimizer compass).
# Inputs: -DBUILD=<this build> -DSOURCE=<source tree> -DWORK=<scratch folder>
#         [-DLAUNCHER=<compiler launcher>] [-DCONFIG=<build type>]
cmake_minimum_required(VERSION 3.20)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${what} failed (${status}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

function(expect text pattern)
  if(NOT text MATCHES "${pattern}")
    message(FATAL_ERROR "expected /${pattern}/ in:\n${text}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(file bin/deconflict lib/cmake/deconflict/deconflictConfig.cmake lib/cmake/deconflict/deconflictConfigVersion.cmake
        include/deconflict/solver/solve.hpp include/deconflict/optimizers/registry.hpp)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
file(GLOB modules ${prefix}/lib*/deconflict/deconflict_pagmo.so ${prefix}/lib/*/deconflict/deconflict_pagmo.so)
if(NOT modules)
  message(FATAL_ERROR "the pagmo module is not installed under ${prefix}")
endif()

# Only the fresh prefix (and the system) on the package search path.
set(configure ${CMAKE_COMMAND} -S ${SOURCE}/examples/external -B ${WORK}/build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_BUILD_TYPE=${CONFIG})
if(LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configuring examples/external" ${configure})
run("building examples/external" ${CMAKE_COMMAND} --build ${WORK}/build -j2)

# The program: its optimizer is listed, solves by name and in a chain, runs
# in a study; pagmo comes from the installed module, found through the run path.
run("running examples/external" ${CMAKE_COMMAND} -E env --unset=DECONFLICT_MODULE_DIR ${WORK}/build/external
    ${WORK}/study)
message(STATUS "examples/external:\n${out}")
expect("${out}" "listed   compass: compass search")
expect("${out}" "compass.step = 0.05 in \\[1e-06, 1\\]")
expect("${out}" "solve    compass: cost [0-9.]+ from the seed's [0-9.]+, feasible, 2000 evaluations")
expect("${out}" "solve    compass\\+ceres: cost [0-9.]+ from the seed's [0-9.]+, feasible")
expect("${out}" "solve    pagmo:de: cost [0-9.]+ from the seed's [0-9.]+, feasible, 2000 evaluations")
expect("${out}" "module   ${prefix}/lib[^\n]*/deconflict/deconflict_pagmo.so")
expect("${out}" "study    16 runs")
expect("${out}" "compass: mean cost [0-9.]+ over 8 runs")
expect("${out}" "pso: mean cost [0-9.]+ over 8 runs")

run("running the README's example" ${WORK}/build/minimal)
expect("${out}" "^cost [0-9.]+ \\(seed [0-9.]+\\), feasible, 1000 evaluations\n$")

# The plugin in the installed CLI: listed as data, and solved with by name.
set(plugin ${WORK}/build/compass_plugin.so)
run("list --json with the plugin" ${CMAKE_COMMAND} -E env DECONFLICT_PLUGINS=${plugin} ${prefix}/bin/deconflict list --json)
string(JSON optimizers LENGTH "${out}" optimizers)
math(EXPR last "${optimizers} - 1")
set(found "")
foreach(i RANGE ${last})
  string(JSON name GET "${out}" optimizers ${i} name)
  if(name STREQUAL "compass")
    string(JSON step GET "${out}" optimizers ${i} parameters 0 default)
    set(found ${step})
  endif()
endforeach()
if(NOT found EQUAL 0.05)
  message(FATAL_ERROR "list --json with the plugin: no compass with step 0.05 among ${optimizers} optimizers")
endif()
run("solve with the plugin's optimizer" ${prefix}/bin/deconflict --plugin ${plugin} solve
    ${SOURCE}/examples/scenarios/star-4.json --optimizer compass+ceres --evaluations 500 --out ${WORK}/star.sol.json --json)
string(JSON optimizer GET "${out}" optimizer)
string(JSON feasible GET "${out}" feasible)
if(NOT optimizer STREQUAL "compass+ceres" OR NOT feasible)
  message(FATAL_ERROR "solve --optimizer compass+ceres with the plugin: ${out}")
endif()
# The plugin's own refusal reaches the user as one line and status 2.
execute_process(COMMAND ${prefix}/bin/deconflict --plugin ${plugin} solve ${SOURCE}/examples/scenarios/star-4.json
                --optimizer compass --set compass.step=0.01 --set compass.min_step=0.1 --out ${WORK}/bad.sol.json
                RESULT_VARIABLE status ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT status EQUAL 2 OR NOT err STREQUAL "deconflict: compass.min_step must not exceed compass.step\n")
  message(FATAL_ERROR "a refused parameter of the plugin: status ${status}, stderr: ${err}")
endif()
file(REMOVE_RECURSE ${WORK})
