# The `deconflict` program: main() and its commands (cmd_*.cpp), on the
# command line's library (cli/).
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(deconflict ${app_sources})
target_link_libraries(deconflict PRIVATE deconflict_cli deconflict_generators deconflict_geo deconflict_warnings)
# TBB is loaded at the first parallel call (tbb_on_demand.cpp defines its
# entry points), so the program is linked without libtbb (--as-needed drops it).
target_sources(deconflict PRIVATE tbb_on_demand.cpp)
set_source_files_properties(tbb_on_demand.cpp PROPERTIES COMPILE_OPTIONS -fvisibility=hidden COMPILE_DEFINITIONS
                            DECONFLICT_TBB_LIBRARY="$<TARGET_SONAME_FILE_NAME:TBB::tbb>")
target_link_options(deconflict PRIVATE LINKER:--as-needed)
# The C++ runtime is linked in: loading and relocating libstdc++.so is most
# of a small run's start (docs/benchmarks/pipeline.md, "Process start"). The program
# exports it (--export-dynamic, optimizers/CMakeLists.txt), so libtbb, the
# modules and plugins, which load libstdc++.so, bind to this one copy for all
# it holds: one exception state, one heap, one set of streams. Not under the
# sanitizers, which must see the runtime's operator new.
if(NOT DECONFLICT_SANITIZE)
  target_link_options(deconflict PRIVATE -static-libstdc++)
endif()

# `deconflict view` writes one self-contained HTML page: its template, script
# and style (apps/view/), three.js (Debian's libjs-three) and dygraphs
# (libjs-dygraphs) are embedded into a generated source at build time.
# Without those packages the command says so and exits 2.
set(three_dir /usr/share/javascript/three)
set(dygraphs_dir /usr/share/javascript/dygraphs)
set(view_names page viewer_js viewer_css licences three orbit_controls dygraphs_js dygraphs_css)
set(view_files ${CMAKE_CURRENT_SOURCE_DIR}/view/page.html ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.js
    ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.css ${CMAKE_CURRENT_SOURCE_DIR}/view/LICENSES.txt)
set(view_libraries ${three_dir}/three.min.js ${three_dir}/examples/js/controls/OrbitControls.js
    ${dygraphs_dir}/dygraph.min.js ${dygraphs_dir}/dygraph.min.css)
foreach(library ${view_libraries})
  if(EXISTS ${library})
    list(APPEND view_files ${library})
  else()
    list(APPEND view_files NONE)
    message(STATUS "deconflict: view off (no ${library}: apt-get install libjs-three libjs-dygraphs)")
  endif()
endforeach()
set(view_depends ${view_files})
list(REMOVE_ITEM view_depends NONE)
string(REPLACE ";" "\\;" view_names_arg "${view_names}")
string(REPLACE ";" "\\;" view_files_arg "${view_files}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp "-DNAMES=${view_names_arg}"
          "-DFILES=${view_files_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
  DEPENDS ${view_depends} ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
  COMMENT "Embedding the view page and three.js")
target_sources(deconflict PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp)
