# libFuzzer targets (clang only: configure with the `asan` preset, which sets
# DEMIX_FUZZ): the scenario reader, the particle CSV reader and the checkpoint
# decoder. Each runs as a bounded test (DEMIX_FUZZ_SECONDS, default 60 s for
# the readers, half that for checkpoints) from the seeds in tests/bad_inputs
# and scenarios/; a crash, a sanitizer report or an exception other than
# InputError fails it, and the input is left in the build folder.
option(DEMIX_FUZZ "Build the libFuzzer targets and run them as tests (clang)" OFF)
set(DEMIX_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz test runs")
if(NOT DEMIX_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DEMIX_FUZZ needs clang (libFuzzer); use the asan preset")
endif()

math(EXPR DEMIX_FUZZ_SECONDS_SHORT "(${DEMIX_FUZZ_SECONDS} + 1) / 2")
set(seeds ${PROJECT_SOURCE_DIR}/tests/bad_inputs ${PROJECT_SOURCE_DIR}/scenarios)
foreach(target scenario particle_csv checkpoint)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE demix_lib)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/crashes_${target}/)
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  set(seconds ${DEMIX_FUZZ_SECONDS})
  set(extra)
  if(target STREQUAL "scenario")
    set(extra -dict=${CMAKE_CURRENT_SOURCE_DIR}/toml.dict)
  elseif(target STREQUAL "checkpoint")
    set(seconds ${DEMIX_FUZZ_SECONDS_SHORT})
  endif()
  add_test(NAME fuzz.${target}
           COMMAND fuzz_${target} -max_total_time=${seconds} -timeout=10 -rss_limit_mb=2048
                   -max_len=65536 -print_final_stats=1 -artifact_prefix=${artifacts} ${extra}
                   ${corpus} ${seeds})
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz TIMEOUT 600
                       ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
