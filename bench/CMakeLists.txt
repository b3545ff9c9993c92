file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(deconflict_bench ${bench_sources})
target_link_libraries(deconflict_bench PRIVATE deconflict_generators deconflict_solver
                      benchmark::benchmark_main deconflict_warnings)

# The paper's simulation study, as a program that writes CSV for deconflict_tools.paper_report.
add_executable(deconflict_paper_study paper_study.cpp)
target_link_libraries(deconflict_paper_study PRIVATE deconflict_cli deconflict_generators deconflict_warnings)

# Large swarms: resolution by parts against N at constant density, one CSV
# row per run, for deconflict_tools.swarm_plot.
add_executable(deconflict_swarm_study swarm_study.cpp)
target_link_libraries(deconflict_swarm_study PRIVATE deconflict_cli deconflict_generators deconflict_warnings)
