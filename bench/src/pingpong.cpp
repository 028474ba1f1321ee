// The loopback transport between two MPI ranks: one-way latency (half a
// round trip) and bandwidth for messages of 8 B to 4 MiB, ranks 0 and 1
// (docs/scaling.md's alpha and beta). Never run by ctest.
//
//   mpirun --oversubscribe -np 2 build/bench/demix_bench_pingpong
#include <mpi.h>

#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (ranks < 2) {
    if (rank == 0) std::fprintf(stderr, "demix_bench_pingpong: needs 2 ranks (mpirun -np 2)\n");
    MPI_Finalize();
    return 2;
  }
  for (int bytes : {8, 1024, 65536, 1 << 20, 1 << 22}) {
    std::vector<char> buf(std::size_t(bytes), 0);
    const int reps = bytes <= 65536 ? 20000 : 200;
    for (int pass = 0; pass < 2; ++pass) {  // a warm-up, then the measured pass
      MPI_Barrier(MPI_COMM_WORLD);
      const double t0 = MPI_Wtime();
      for (int r = 0; r < reps; ++r) {
        if (rank == 0) {
          MPI_Send(buf.data(), bytes, MPI_CHAR, 1, 0, MPI_COMM_WORLD);
          MPI_Recv(buf.data(), bytes, MPI_CHAR, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        } else if (rank == 1) {
          MPI_Recv(buf.data(), bytes, MPI_CHAR, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          MPI_Send(buf.data(), bytes, MPI_CHAR, 0, 0, MPI_COMM_WORLD);
        }
      }
      const double one_way = (MPI_Wtime() - t0) / reps / 2;  // s
      if (pass == 1 && rank == 0)
        std::printf("%8d B: %9.2f us one way, %8.1f MB/s\n", bytes, one_way * 1e6,
                    bytes / one_way / 1e6);
    }
  }
  MPI_Finalize();
  return 0;
}
