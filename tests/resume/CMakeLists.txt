# Runs that stop, are killed, blow up or cannot write, through the real demix
# binary (run_safety.py): kill/resume at random moments, SIGINT and SIGTERM,
# damaged checkpoints, blow-up, existing outputs, a busy folder, full and
# read-only disks.
if(NOT DEMIX_PYTHON3)
  message(WARNING "python3 not found: the run-safety tests are not run")
  return()
endif()
foreach(test kill sigint sigterm damaged blowup existing busy devfull tinyfs mesh)
  add_test(NAME run_safety.${test}
           COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_safety.py $<TARGET_FILE:demix>
                   ${CMAKE_CURRENT_BINARY_DIR}/work ${test})
  # OMP_WAIT_POLICY=PASSIVE: on a busy machine (tests run in parallel), spinning
  # OpenMP threads slow each other down many times over.
  set_tests_properties(run_safety.${test} PROPERTIES LABELS run_safety TIMEOUT 900
                       SKIP_RETURN_CODE 77 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endforeach()
