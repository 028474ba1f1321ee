# The validation suite: published DEM benchmarks and closed forms, run as
# real scenarios (validate.py; docs/validation.md is its --markdown output).
add_executable(demix_trace trace.cpp)
target_link_libraries(demix_trace PRIVATE demix_lib)

if(NOT DEMIX_PYTHON3)
  message(WARNING "python3 not found: the validation suite is not run")
  return()
endif()
# One CTest test per case, named validation.<case>.
execute_process(COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validate.py --list
                OUTPUT_VARIABLE demix_cases OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE demix_list_failed)
if(demix_list_failed)
  message(FATAL_ERROR "tests/validation/validate.py --list failed")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/validate.py ${CMAKE_CURRENT_SOURCE_DIR}/cases.py)
string(REPLACE "\n" ";" demix_cases "${demix_cases}")
foreach(c ${demix_cases})
  add_test(NAME validation.${c}
           COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validate.py
                   --demix $<TARGET_FILE:demix> --trace $<TARGET_FILE:demix_trace>
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work --case ${c})
  set_tests_properties(validation.${c} PROPERTIES LABELS validation TIMEOUT 300)
endforeach()

# docs/validation.md: the table of every case, expected against measured.
add_custom_target(validation_doc
  COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validate.py
          --demix $<TARGET_FILE:demix> --trace $<TARGET_FILE:demix_trace>
          --work ${CMAKE_CURRENT_BINARY_DIR}/work --all
          --markdown ${PROJECT_SOURCE_DIR}/docs/validation.md
  DEPENDS demix demix_trace
  COMMENT "Running the validation suite into docs/validation.md"
  VERBATIM)
