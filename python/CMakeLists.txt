# The Python module `deconflict`: the compiled part `_deconflict` (pybind11)
# and the pure-Python package around it, laid out in build/python/deconflict/
# so that PYTHONPATH=build/python imports it from the build tree.
set(DECONFLICT_WITH_PYTHON OFF)
if(DECONFLICT_PYTHON AND DECONFLICT_SANITIZE)
  # /usr/bin/python3 is not built with ASan: it cannot load an instrumented
  # extension without LD_PRELOAD of libasan, which then reports the
  # interpreter's own allocations.
  message(STATUS "deconflict: Python module off (DECONFLICT_SANITIZE=ON: an ASan extension cannot load into /usr/bin/python3); Python tests not registered")
elseif(DECONFLICT_PYTHON)
  # Debian's interpreter, whose dist-packages hold numpy, scipy and optuna
  # (not a python3 that happens to come first on PATH).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(DECONFLICT_WITH_PYTHON ON)
    message(STATUS "deconflict: Python module on (${Python3_EXECUTABLE} ${Python3_VERSION}, pybind11 ${pybind11_VERSION}): PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
  else()
    message(STATUS "deconflict: Python module off (needs Python 3 with its headers and pybind11; Debian: python3-dev pybind11-dev)")
  endif()
else()
  message(STATUS "deconflict: Python module off (DECONFLICT_PYTHON=OFF)")
endif()
if(NOT DECONFLICT_WITH_PYTHON)
  return()
endif()

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/deconflict)
pybind11_add_module(_deconflict module.cpp optimizer_adapter.cpp)
target_link_libraries(_deconflict PRIVATE deconflict_cli deconflict_generators deconflict_study deconflict_warnings)
set_target_properties(_deconflict PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python files are linked, not copied: an edit shows without a build.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deconflict/*.py)
file(MAKE_DIRECTORY ${package_dir})
foreach(source ${package_sources})
  get_filename_component(file ${source} NAME)
  file(CREATE_LINK ${source} ${package_dir}/${file} SYMBOLIC)
endforeach()

# What `pip install .` puts into the package (setup.py): this module and the
# library's modules, which the target python_package builds; pip_files.txt
# lists their files, the module first.
get_property(library_modules GLOBAL PROPERTY DECONFLICT_MODULES)
add_custom_target(python_package)
add_dependencies(python_package _deconflict ${library_modules})
set(pip_files "$<TARGET_FILE:_deconflict>")
foreach(module ${library_modules})
  string(APPEND pip_files "\n$<TARGET_FILE:${module}>")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pip_files.txt CONTENT "${pip_files}\n")

# Debian's interpreter reads /usr/lib/python3/dist-packages and, under
# /usr/local, /usr/local/lib/python3.X/dist-packages.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(python_install_default lib/python3/dist-packages)
else()
  set(python_install_default lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(DECONFLICT_PYTHON_INSTALL_DIR ${python_install_default} CACHE STRING
    "Where `cmake --install` puts the Python package, relative to the prefix")
install(TARGETS _deconflict LIBRARY DESTINATION ${DECONFLICT_PYTHON_INSTALL_DIR}/deconflict COMPONENT python)
install(FILES ${package_sources} DESTINATION ${DECONFLICT_PYTHON_INSTALL_DIR}/deconflict COMPONENT python)

# The Python tests and examples, each a ctest, run by Debian's interpreter
# with the build tree's package first on the path.
if(DECONFLICT_BUILD_TESTS)
  set(python_env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} PYTHONDONTWRITEBYTECODE=1)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  file(GLOB python_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
  set(python_tests python_module)
  foreach(example ${python_examples})
    get_filename_component(name ${example} NAME_WE)
    add_test(NAME python_example_${name} COMMAND ${Python3_EXECUTABLE} ${example})
    list(APPEND python_tests python_example_${name})
  endforeach()
  set_tests_properties(${python_tests} PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
endif()

# `cmake --install` of the Python component into a fresh prefix gives a
# package that imports and solves from there.
if(DECONFLICT_BUILD_TESTS)
  set(prefix ${CMAKE_CURRENT_BINARY_DIR}/installed)
  add_test(NAME python_installed
           COMMAND sh -c "rm -rf '${prefix}' && '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${prefix}' --component python >/dev/null && cd / && PYTHONPATH='${prefix}/${DECONFLICT_PYTHON_INSTALL_DIR}' '${Python3_EXECUTABLE}' -c \"import deconflict; assert deconflict.__file__.startswith('${prefix}/'); assert deconflict.solve(deconflict.Scenario.generate('random', uavs=3)).feasible\"")
endif()

# `pip install .` into a fresh virtual environment, taking the package from
# this build (tests/pip_install.py). Needs Debian's python3-venv (ensurepip),
# python3-pip, python3-setuptools and python3-wheel (scripts/setup.sh).
if(DECONFLICT_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import importlib.util as u, sys; sys.exit(not all(u.find_spec(m) for m in ('ensurepip', 'pip', 'setuptools', 'wheel')))"
                  RESULT_VARIABLE pip_missing OUTPUT_QUIET ERROR_QUIET)
  if(pip_missing)
    message(STATUS "deconflict: the pip install test is not registered (Debian: python3-venv python3-pip python3-setuptools python3-wheel)")
  else()
    add_test(NAME python_pip_install
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/pip_install.py ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip-install)
    set_tests_properties(python_pip_install PROPERTIES TIMEOUT 300)
  endif()
endif()
