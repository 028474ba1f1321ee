// The MPI unit tests' main: MPI for the whole run, Google Test's report on
// rank 0 only (every rank runs every test: each test is collective).
#include <gtest/gtest.h>

#include "demix/parallel/comm.hpp"

int main(int argc, char** argv) {
  const demix::parallel::Session mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (demix::parallel::rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
