# Benchmarks (never run by ctest): Google Benchmark micro-benchmarks of the
# engine's kernels, and demix_bench_scale, the engine on a tiled settled bed.
# `make bench` runs bench/run-bench, which also times demix against the peers.
find_package(benchmark REQUIRED)

add_library(demix_bench_bed STATIC src/bed.cpp)
target_link_libraries(demix_bench_bed PUBLIC demix_lib PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(demix_bench_bed PRIVATE DEMIX_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(demix_bench src/micro.cpp)
target_link_libraries(demix_bench PRIVATE demix_bench_bed benchmark::benchmark)

add_executable(demix_bench_scale src/scale.cpp)
target_link_libraries(demix_bench_scale PRIVATE demix_bench_bed)

# The loopback MPI transport's latency and bandwidth (docs/scaling.md).
add_executable(demix_bench_pingpong src/pingpong.cpp)
target_link_libraries(demix_bench_pingpong PRIVATE MPI::MPI_CXX demix_warnings)
