# The paper's measures through the real binary, for every size distribution:
# one CTest test per case of run_distributions.py, named analysis.<case>.
if(NOT DEMIX_PYTHON3)
  message(WARNING "python3 not found: the analysis runs are not tested")
  return()
endif()
execute_process(COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_distributions.py --list
                OUTPUT_VARIABLE demix_analysis_cases OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE demix_analysis_list_failed)
if(demix_analysis_list_failed)
  message(FATAL_ERROR "tests/analysis/run_distributions.py --list failed")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/run_distributions.py)
string(REPLACE "\n" ";" demix_analysis_cases "${demix_analysis_cases}")
foreach(c ${demix_analysis_cases})
  add_test(NAME analysis.${c}
           COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_distributions.py
                   --demix $<TARGET_FILE:demix> --work ${CMAKE_CURRENT_BINARY_DIR}/work
                   --case ${c})
  set_tests_properties(analysis.${c} PROPERTIES LABELS analysis TIMEOUT 300)
endforeach()
