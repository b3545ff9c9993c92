deconflict_library(study DEPS deconflict_solver deconflict_generators)
# MPI is the module deconflict_mpi.so (study/mpi/transport.cpp, the one file
# that includes <mpi.h>), loaded by `study run` only under an MPI launcher,
# so no program links libmpi. Without MPI, study/mpi.cpp is a world of one.
if(DECONFLICT_WITH_MPI)
  deconflict_module(mpi SOURCES mpi/transport.cpp LIBS MPI::MPI_CXX)
  add_dependencies(deconflict_study deconflict_mpi)
endif()
set_property(SOURCE mpi.cpp APPEND PROPERTY COMPILE_DEFINITIONS DECONFLICT_WITH_MPI=$<BOOL:${DECONFLICT_WITH_MPI}>)

# The targets built on this library live in apps/ and tests/, which are added
# after this folder: wire them once the top-level file is done.
function(deconflict_wire_study)
  target_link_libraries(deconflict PRIVATE deconflict_study)
  # `study report` and `plot` run the Python tools from the source tree (scripts/).
  target_compile_definitions(deconflict PRIVATE DECONFLICT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(test test_study test_study_suite test_study_mpi test_hardening)
    if(TARGET ${test})
      target_link_libraries(${test} PRIVATE deconflict_study)
      # The test also checks the CLI's exit statuses.
      add_dependencies(${test} deconflict)
      target_compile_definitions(${test} PRIVATE DECONFLICT_CLI="$<TARGET_FILE:deconflict>")
    endif()
  endforeach()
  if(TARGET test_study_mpi)  # only in a build with MPI (tests/CMakeLists.txt)
    target_compile_definitions(test_study_mpi PRIVATE DECONFLICT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL deconflict_wire_study)
