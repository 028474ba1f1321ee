# Runs over MPI ranks (check_ranks.py, through mpirun and the real binary):
# scenarios/paper.toml with 0.3 s of stirring (after its own settling),
# gives byte-identical outputs serially and on 1-4 ranks, each with 1 and 2
# threads per rank (issue 12's matrix); a run killed under 2 ranks resumes
# under 3 to the same bytes; the drum (a rotating STL mesh) on 2 ranks gives
# the serial bytes; refused runs and resumes exit 2 with one message;
# `demix validate --ranks N` reports the decomposition of the placed particles.
# --oversubscribe: more ranks than cores; as root, Open MPI needs the two
# OMPI_ALLOW_RUN_AS_ROOT variables. mpi_yield_when_idle: a rank waiting for a
# message yields its core instead of polling (more ranks than cores: two
# polling ranks on 2 cores ran a 30 s test for 12 minutes). PROCESSORS 2: a
# test of several ranks (or of 2 threads) has the machine's two cores to
# itself under ctest -j2: every step waits for every rank, so a rank that
# shares a core with another test's process makes each step wait for its
# time slice (the 4-rank halo test beside the serial reference: 160 s, alone
# a few seconds).
if(NOT DEMIX_PYTHON3)
  message(WARNING "python3 not found: the MPI tests are not run")
  return()
endif()
set(DEMIX_MPI_ENV "OMP_WAIT_POLICY=PASSIVE" "OMPI_ALLOW_RUN_AS_ROOT=1"
                  "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" "OMPI_MCA_rmaps_base_oversubscribe=1"
                  "OMPI_MCA_mpi_yield_when_idle=1")
set(DEMIX_CHECK_RANKS ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_ranks.py
                      $<TARGET_FILE:demix> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME parallel.serial COMMAND ${DEMIX_CHECK_RANKS} serial)
set_tests_properties(parallel.serial PROPERTIES LABELS parallel TIMEOUT 600
                     FIXTURES_SETUP parallel_reference ENVIRONMENT "${DEMIX_MPI_ENV}"
                     PROCESSORS 2)
foreach(config 1x1 1x2 2x1 2x2 3x1 3x2 4x1 4x2)
  string(REPLACE "x" ";" rt ${config})
  list(GET rt 0 ranks)
  list(GET rt 1 threads)
  add_test(NAME parallel.ranks${ranks}.threads${threads}
           COMMAND ${DEMIX_CHECK_RANKS} identical ${ranks} ${threads})
  set_tests_properties(parallel.ranks${ranks}.threads${threads} PROPERTIES
                       LABELS parallel TIMEOUT 900 FIXTURES_REQUIRED parallel_reference
                       ENVIRONMENT "${DEMIX_MPI_ENV}" PROCESSORS 2)
endforeach()
add_test(NAME parallel.kill_resume COMMAND ${DEMIX_CHECK_RANKS} resume)
set_tests_properties(parallel.kill_resume PROPERTIES LABELS parallel TIMEOUT 900
                     FIXTURES_REQUIRED parallel_reference ENVIRONMENT "${DEMIX_MPI_ENV}"
                     PROCESSORS 2)
add_test(NAME parallel.drum COMMAND ${DEMIX_CHECK_RANKS} drum)
set_tests_properties(parallel.drum PROPERTIES LABELS parallel TIMEOUT 900
                     ENVIRONMENT "${DEMIX_MPI_ENV}" PROCESSORS 2)
add_test(NAME parallel.refused COMMAND ${DEMIX_CHECK_RANKS} refused)
set_tests_properties(parallel.refused PROPERTIES LABELS parallel TIMEOUT 600
                     FIXTURES_REQUIRED parallel_reference ENVIRONMENT "${DEMIX_MPI_ENV}")
add_test(NAME parallel.stopped COMMAND ${DEMIX_CHECK_RANKS} stopped)
set_tests_properties(parallel.stopped PROPERTIES LABELS parallel TIMEOUT 900
                     FIXTURES_REQUIRED parallel_reference ENVIRONMENT "${DEMIX_MPI_ENV}"
                     PROCESSORS 2)
add_test(NAME parallel.validate COMMAND ${DEMIX_CHECK_RANKS} validate)
set_tests_properties(parallel.validate PROPERTIES LABELS parallel TIMEOUT 600
                     ENVIRONMENT "${DEMIX_MPI_ENV}")

# The byte transfers, the decomposition, the load decision, the particles'
# packing, and the halo exchange and migration against the serial engine
# (unit/), on 3 and 4 ranks.
find_package(GTest REQUIRED)
add_executable(demix_parallel_tests unit/main.cpp unit/comm_test.cpp unit/decomposition_test.cpp
                                    unit/load_balance_test.cpp
                                    unit/halo_test.cpp unit/particle_pack_test.cpp)
target_link_libraries(demix_parallel_tests PRIVATE demix_lib GTest::gtest)
foreach(ranks 3 4)
  add_test(NAME parallel.halo.ranks${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks}
                   $<TARGET_FILE:demix_parallel_tests>)
  set_tests_properties(parallel.halo.ranks${ranks} PROPERTIES LABELS parallel TIMEOUT 900
                       ENVIRONMENT "${DEMIX_MPI_ENV};OMP_NUM_THREADS=1" PROCESSORS 2)
endforeach()
