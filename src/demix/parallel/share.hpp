// One rank's share of the particles, and how it changes: the particles the
// rank owns (those in its subdomain at the last list rebuild) and copies
// (ghosts) of the others' that one of them can list: those within
// r + r_max + skin of it, r a ghost's own radius.
//
// Determinism: a rank lists and evaluates every pair that touches one of its
// particles exactly as a serial run does. Its particles are sorted by the
// cells of the whole system, then id (neighbor/), so its order is a
// subsequence of the serial order; a pair across a boundary is evaluated on
// both ranks, in the same orientation, from the same (bit-identical) states
// and spring, so each particle's force is summed in the serial order. Ghosts
// take their owners' predicted positions and velocities every step.
//
// Contact history: at a rebuild each owned particle carries the springs of
// its contacts, keyed by the pair's global ids (oriented from the lower id),
// to its new owner, which looks them up when it lists the pair again.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "demix/engine/domain.hpp"
#include "demix/parallel/comm.hpp"
#include "demix/parallel/decomposition.hpp"
#include "demix/parallel/load_balance.hpp"

namespace demix::parallel {

/// max/mean particles per rank over the run's list rebuilds.
struct Imbalance {
  double min = std::numeric_limits<double>::infinity(), max = 0.0, sum = 0.0;
  std::uint64_t samples = 0;
  std::uint64_t rebalances = 0;  ///< new cuts after the first
  void add(double v) { min = std::min(min, v), max = std::max(max, v), sum += v, ++samples; }
  double mean() const { return samples ? sum / double(samples) : 0.0; }
};

/// Where each rank's time went over this session's steps, up to the last
/// gather (s; rank r's at [r]): computing in its steps; waiting in them for
/// the other ranks (the ghosts, the reductions, a rebuild's exchanges); and
/// between two steps (rank 0: the runner's work, its outputs among it; the
/// others: waiting for rank 0's next command, and their part of a gather).
struct RankTimes {
  std::vector<double> compute_s, waiting_s, between_steps_s;
};

class Share final : public RankDomain {
 public:
  Share(MPI_Comm comm, double skin, bool gear, Rebalance rebalance);
  ~Share() override;
  Share(const Share&) = delete;
  Share& operator=(const Share&) = delete;

  double refresh_ghosts(Particles& p, double moved) override;
  void rebuild(Particles& p, NeighborSearch& nb, const WallSet& walls) override;
  const std::vector<std::uint8_t>& owned() const override { return owned_; }
  ForceStats sum_over_ranks(const ForceStats& mine) override;

  /// Rank 0's whole system (null on the others) cut into the ranks' shares
  /// (p, nb), new cuts first. Collective.
  void scatter(const Particles* whole, const NeighborSearch* whole_nb, Particles& p,
               NeighborSearch& nb);
  /// The owned particles of every share, their lists and springs, into rank
  /// 0's whole system (null on the others), in the serial order. Collective.
  void gather(Particles& p, const NeighborSearch& nb, Particles* whole, NeighborSearch* whole_nb);

  /// Around each step of the share (a step's ghost refresh and force
  /// pass, and the rebuild, count their waits for the other ranks apart).
  void begin_step();
  void end_step();

  const Imbalance& imbalance() const { return imbalance_; }
  /// Every rank's, as of the last gather (on rank 0; empty before it).
  const RankTimes& times() const { return times_; }
  void set_imbalance(const Imbalance& i) { imbalance_ = i; }
  std::size_t owned_count() const;
  int rank() const { return me_; }
  int ranks() const { return size_; }
  const Decomposition& decomposition() const { return dec_; }

 private:
  /// The ghosts exchanged with one other rank, both lists in id order.
  struct Link {
    int rank = 0;
    std::vector<std::uint32_t> send, recv;  ///< local indices
    std::vector<double> out, in;            ///< buffers
  };
  double reach(double r) const { return ghost_reach(r, r_max_, skin_); }
  /// The links of the share's ghosts, from the reference positions.
  void plan_links(const Particles& p, const NeighborSearch& nb);
  /// The imbalance of the interval that ends; new cuts if above the threshold.
  void check_balance(const Particles& p);
  /// f(), its time counted as waiting for the other ranks, not as work.
  template <class F>
  decltype(auto) waiting(F&& f);

  MPI_Comm comm_;
  int me_ = 0, size_ = 1;
  double skin_;
  bool gear_;
  Rebalance rebalance_;
  // This rank's compute time (s): since the last balance check, over how
  // many steps, and the step now; its estimate per owned particle and step.
  double busy_ = 0.0, step_start_ = 0.0, waited_ = 0.0;
  // This rank's totals over the session, and when its last step ended.
  double compute_total_ = 0.0, waited_total_ = 0.0, between_total_ = 0.0;
  double last_step_end_ = -1.0;
  RankTimes times_;
  std::uint64_t busy_steps_ = 0;
  double cost_ = 0.0;
  Decomposition dec_;
  std::uint64_t n_global_ = 0;
  double r_max_ = 0.0;
  std::vector<std::uint8_t> owned_;
  /// Per local particle, its place in the serial order with the id: the
  /// cell at the last rebuild, or (after a scatter) its index in the whole.
  std::vector<std::uint64_t> key_;
  std::vector<Link> links_;
  std::vector<MPI_Request> requests_;  ///< of a ghost refresh (kept: no allocation per step)
  Imbalance imbalance_;
  MPI_Datatype stats_type_;  ///< pairs, walls, largest overlap (doubles)
  MPI_Op stats_op_;          ///< sum, sum, max
};

}  // namespace demix::parallel
