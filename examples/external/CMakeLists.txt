# An outside project using the installed deconflict package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(deconflict_external LANGUAGES CXX)

find_package(deconflict 0.1 REQUIRED)

# The README's example: an optimizer registered at run time, then solve().
add_executable(minimal minimal.cpp)
target_link_libraries(minimal PRIVATE deconflict::deconflict)

# The same with compass search, by name, in a chain, in a study, beside pagmo.
add_executable(external main.cpp)
target_link_libraries(external PRIVATE deconflict::deconflict)

# A plugin for the deconflict program: headers only, since it binds to the
# program loading it (linking the libraries would give it a registry of its own).
add_library(compass_plugin MODULE plugin.cpp)
set_target_properties(compass_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(compass_plugin PRIVATE deconflict::plugin)
