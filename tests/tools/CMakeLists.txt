# Tests of the Python tools (tools/*.py), run with the system Python 3, which
# scripts/install-deps provides with numpy and matplotlib.
if(DEMIX_PYTHON3)
  add_test(NAME tools.paper_figures
           COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_figures.py)
  set_tests_properties(tools.paper_figures PROPERTIES LABELS tools TIMEOUT 600
                       ENVIRONMENT "MPLBACKEND=Agg")
  # The ensemble statistics (t interval, verdicts, sweep.json) on constructed numbers.
  add_test(NAME tools.stats COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_stats.py)
  set_tests_properties(tools.stats PROPERTIES LABELS tools TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")
else()
  message(WARNING "python3 not found: the tests of tools/ are not run")
endif()
