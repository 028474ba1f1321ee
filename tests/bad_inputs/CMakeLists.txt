# Bad inputs: every row of cases.txt is one test, run through the real demix
# binary by check_case.py (exit code, message substring, a short message, no
# crash). Add a case: a row in cases.txt and its <name>.toml (and .csv) here.
if(NOT DEMIX_PYTHON3)
  message(WARNING "python3 not found: the bad-input tests are not run")
  return()
endif()
# Only the names are taken from the table here (the rows hold brackets and
# semicolons, which CMake lists do not survive); check_case.py reads the rest.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt DEMIX_BAD_INPUT_TABLE)
string(REGEX MATCHALL "\n[a-z0-9_]+ +\\| " DEMIX_BAD_INPUT_NAMES "\n${DEMIX_BAD_INPUT_TABLE}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt)
foreach(match IN LISTS DEMIX_BAD_INPUT_NAMES)
  string(REGEX REPLACE "[\n |]" "" name "${match}")
  add_test(NAME bad_input.${name}
           COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_case.py $<TARGET_FILE:demix>
                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch ${name})
  set_tests_properties(bad_input.${name} PROPERTIES LABELS bad_input TIMEOUT 60)
endforeach()

# validate and run agree on every case above, on scenarios/ and on the good
# scenarios of agreement/: both refuse (exit 2) or both accept.
add_test(NAME bad_input.validate_agrees_with_run
         COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_agreement.py
                 $<TARGET_FILE:demix> ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/scenarios
                 ${CMAKE_CURRENT_BINARY_DIR}/agreement_scratch)
set_tests_properties(bad_input.validate_agrees_with_run PROPERTIES LABELS bad_input TIMEOUT 900
                     ENVIRONMENT OMP_NUM_THREADS=1)
