# ParaView output read back with a real VTK reader (Debian's python3-vtk9).
if(DEMIX_PYTHON3)
  execute_process(COMMAND ${DEMIX_PYTHON3} -c "import vtk" RESULT_VARIABLE demix_no_vtk
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(DEMIX_PYTHON3 AND demix_no_vtk EQUAL 0)
  add_test(NAME vtk.read_back
           COMMAND ${DEMIX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_output.py
                   $<TARGET_FILE:demix> ${CMAKE_CURRENT_SOURCE_DIR}/vtk_case.toml
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(vtk.read_back PROPERTIES LABELS vtk TIMEOUT 120)
else()
  message(WARNING "python3 with vtk (python3-vtk9) not found: the VTK read-back test is not run")
endif()
