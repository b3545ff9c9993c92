# The command line's library, shared by the `deconflict` program (apps/),
# bench/'s study programs and the Python module: the progress line, Ctrl-C
# and the printed summary (progress.hpp), and the solver's options as the
# command line reads them (solve_options.hpp).
add_library(deconflict_cli STATIC progress.cpp solve_options.cpp)
target_link_libraries(deconflict_cli PUBLIC deconflict_solver deconflict_generators CLI11::CLI11
                      PRIVATE deconflict_warnings)
