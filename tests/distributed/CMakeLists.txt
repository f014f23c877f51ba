# Distributed builds under mpirun (label mpi): only with GRASPMAP_MPI and an mpiexec. The
# reference maps are built once (fixture) and every case compares its files with them.
if(NOT GRASPMAP_MPI OR NOT MPIEXEC_EXECUTABLE)
  return()
endif()
set(script ${CMAKE_CURRENT_SOURCE_DIR}/mpi_tests.sh)
set(work ${CMAKE_CURRENT_BINARY_DIR}/mpi)
add_test(NAME mpi.reference
         COMMAND ${script} $<TARGET_FILE:graspmap_cli> ${MPIEXEC_EXECUTABLE} ${work} reference)
set_tests_properties(mpi.reference PROPERTIES FIXTURES_SETUP mpi_reference LABELS mpi
                     TIMEOUT 300)
foreach(case grasp-map capmap grasp-map-resume capmap-resume plain-run)
  add_test(NAME mpi.${case}
           COMMAND ${script} $<TARGET_FILE:graspmap_cli> ${MPIEXEC_EXECUTABLE} ${work} ${case})
  # RUN_SERIAL: the cases oversubscribe the cores already; in parallel a kill could come late.
  set_tests_properties(mpi.${case} PROPERTIES FIXTURES_REQUIRED mpi_reference LABELS mpi
                       TIMEOUT 300 RUN_SERIAL ON)
endforeach()
