# ParaView output read back with a real VTK reader (Debian's python3-vtk9).
find_program(DEMIX_VTK_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DEMIX_VTK_PYTHON)
  execute_process(COMMAND ${DEMIX_VTK_PYTHON} -c "import vtk" RESULT_VARIABLE demix_no_vtk
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(DEMIX_VTK_PYTHON AND demix_no_vtk EQUAL 0)
  add_test(NAME vtk.read_back
           COMMAND ${DEMIX_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_output.py
                   $<TARGET_FILE:demix> ${CMAKE_CURRENT_SOURCE_DIR}/vtk_case.toml
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(vtk.read_back PROPERTIES LABELS vtk TIMEOUT 120)
else()
  message(WARNING "python3 with vtk (python3-vtk9) not found: the VTK read-back test is not run")
endif()
