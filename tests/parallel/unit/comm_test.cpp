// The byte transfers of parallel/comm: all_to_all hands every rank what each
// sent it (empty buffers included, this rank's own one back as it was), and
// buffers larger than a piece travel in order, whole. The pieces here are a
// few bytes, so that the splitting runs without gigabytes.
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "demix/parallel/comm.hpp"

namespace demix::parallel {
namespace {

/// What rank `from` sends rank `to`: a length that differs per pair (zero
/// for some), bytes that name both and their place.
Bytes message(int from, int to) {
  Bytes b(std::size_t((from * 7 + to * 3) % 11));
  for (std::size_t k = 0; k < b.size(); ++k)
    b[k] = char(from * 31 + to * 17 + int(k));
  return b;
}

TEST(AllToAll, EveryRankGetsWhatEachSentIt) {
  const int me = rank(), n = ranks();
  for (std::size_t piece : {kMaxPieceBytes, std::size_t(3), std::size_t(1)}) {
    std::vector<Bytes> to;
    for (int r = 0; r < n; ++r)
      to.push_back(message(me, r));
    const std::vector<Bytes> from = all_to_all(to, MPI_COMM_WORLD, piece);
    ASSERT_EQ(from.size(), std::size_t(n));
    for (int r = 0; r < n; ++r)
      EXPECT_EQ(from[std::size_t(r)], message(r, me)) << "from rank " << r << ", piece " << piece;
  }
}

TEST(SendBytes, ABufferLargerThanAPieceArrivesWhole) {
  const int me = rank(), n = ranks();
  Bytes big(23);
  for (std::size_t k = 0; k < big.size(); ++k)
    big[k] = char(k * 5 + 1);
  // Rank r sends rank 0 the buffer and then an empty one, in pieces of 5.
  if (me != 0) {
    send_bytes(big, 0, MPI_COMM_WORLD, 5);
    send_bytes(Bytes{}, 0, MPI_COMM_WORLD, 5);
    return;
  }
  for (int r = 1; r < n; ++r) {
    EXPECT_EQ(recv_bytes(r, MPI_COMM_WORLD, 5), big) << "from rank " << r;
    EXPECT_TRUE(recv_bytes(r, MPI_COMM_WORLD, 5).empty()) << "from rank " << r;
  }
}

}  // namespace
}  // namespace demix::parallel
