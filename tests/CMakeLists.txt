find_package(GTest REQUIRED)
include(GoogleTest)

# Fast unit tests: one binary, mirroring src/demix/.
file(GLOB_RECURSE DEMIX_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(demix_unit_tests ${DEMIX_UNIT_TESTS})
target_link_libraries(demix_unit_tests PRIVATE demix_lib GTest::gtest_main)
target_compile_definitions(demix_unit_tests PRIVATE
  DEMIX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DEMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(demix_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Scenario tests: short simulations checked against physics.
file(GLOB_RECURSE DEMIX_SCENARIO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp)
if(DEMIX_SCENARIO_TESTS)
  add_executable(demix_scenario_tests ${DEMIX_SCENARIO_TESTS})
  target_link_libraries(demix_scenario_tests PRIVATE demix_lib GTest::gtest_main)
  target_compile_definitions(demix_scenario_tests PRIVATE
    DEMIX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DEMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEMIX_BINARY="$<TARGET_FILE:demix>")
  add_dependencies(demix_scenario_tests demix)
  # Small systems: one thread each (OpenMP fork/join per step would dominate,
  # and ctest runs tests side by side).
  gtest_discover_tests(demix_scenario_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS scenario ENVIRONMENT OMP_NUM_THREADS=1)
endif()

# The Python of the script-driven suites: Debian's /usr/bin/python3, which
# scripts/install-deps gives numpy, matplotlib and vtk. Never a python3 found
# earlier on PATH (pyenv, a venv): it lacks those modules.
set(DEMIX_PYTHON3 /usr/bin/python3)
if(NOT EXISTS ${DEMIX_PYTHON3})
  message(WARNING "${DEMIX_PYTHON3} not found (scripts/install-deps installs it): "
                  "the script-driven test suites are not run")
  unset(DEMIX_PYTHON3)
endif()

# Further suites (validation, bad inputs, CLI) add their own CMakeLists.
file(GLOB DEMIX_TEST_SUBDIRS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(sub ${DEMIX_TEST_SUBDIRS})
  get_filename_component(dir ${sub} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
