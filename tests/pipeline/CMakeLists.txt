# The paper's pipeline end to end on a reduced case: demix paper (three runs,
# figures, report), then every CSV column present and finite, every figure
# written.
add_test(NAME pipeline.paper_quick
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paper_pipeline.py
                 $<TARGET_FILE:demix> ${CMAKE_CURRENT_BINARY_DIR}/paper_quick)
set_tests_properties(pipeline.paper_quick PROPERTIES LABELS pipeline TIMEOUT 600)
# What `demix paper` does with an existing folder (complete, another study's,
# foreign, older): no study is run, so it is fast, and runs in every build.
add_test(NAME pipeline.paper_folders
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paper_folders.py
                 $<TARGET_FILE:demix> ${CMAKE_CURRENT_BINARY_DIR}/paper_folders ${PROJECT_SOURCE_DIR})
set_tests_properties(pipeline.paper_folders PROPERTIES LABELS study TIMEOUT 300)
