# `demix sweep` through the real binary: bad grids refused before any run,
# a 2 x 2 sweep (two friction values, two seeds) with its sweep.json checked
# against the runs' summaries, and the same sweep killed and resumed.
if(NOT DEMIX_PYTHON3)
  message(WARNING "python3 not found: the sweep test is not run")
  return()
endif()
add_test(NAME sweep.friction_seeds
         COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.py $<TARGET_FILE:demix>
                 ${CMAKE_CURRENT_BINARY_DIR}/work ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep.friction_seeds PROPERTIES LABELS sweep TIMEOUT 600
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;MPLBACKEND=Agg")
