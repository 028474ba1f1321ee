// Internals of the force pass (engine/forces.cpp), declared for the tests
// that compare the forms it has of one computation: the pair listing's
// reference (scalar) and AVX-512 forms, and the contact kernels' vectorised
// loops against their one-contact runs. Not part of the engine's API.
#pragma once

#include <cstddef>
#include <cstdint>

#include "demix/contact/laws.hpp"
#include "demix/engine/force_workspace.hpp"
#include "demix/neighbor/neighbor_list.hpp"
#include "demix/particles/particles.hpp"

/// 1 when the build lists touching pairs with AVX-512 (else the scalar form).
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__BMI2__)
#define DEMIX_AVX512_LISTING 1
#else
#define DEMIX_AVX512_LISTING 0
#endif

namespace demix::detail {

/// Lists the touching pairs of rows [i0, i1) in b (ascending entry) with
/// their geometry (x_i - x_j, its square, the radii) and springs, gives each
/// its reaction slot (slot0, slot0 + 1, ...; `zero_slot` for the entries that
/// do not touch) and clears the springs of the entries that do not touch.
/// Returns the count. b must hold the rows' entries plus 8. The reference
/// form.
std::size_t list_touching_pairs_scalar(const Particles& p, PairList& pl, std::uint32_t i0,
                                       std::uint32_t i1, ForceWorkspace::Block& b,
                                       std::uint32_t* slot, std::uint32_t zero_slot);

#if DEMIX_AVX512_LISTING
/// list_touching_pairs_scalar() eight entries at a time (the same test, the
/// same operations in the same order, so the same pairs and values): the
/// entries of the block are taken in runs of eight whatever their rows, the
/// touching ones compressed into the lists. rows[e] is the row of entry e
/// (NeighborSearch::entry_rows()). From the particles' records
/// (ParticleRecords, fill_records()) the listing reads the places; if
/// records.prefetch_ahead is set, it also prefetches the places and motions
/// of the partners that many entries ahead, for itself and the law's kernel.
std::size_t list_touching_pairs_avx512(PairList& pl, const std::uint32_t* rows,
                                       const ParticleRecords& records, std::uint32_t i0,
                                       std::uint32_t i1, ForceWorkspace::Block& b,
                                       std::uint32_t* slot, std::uint32_t zero_slot);
#endif

#if DEMIX_AVX512_LISTING
/// The paper law's pair kernel with AVX-512 intrinsics and fast reciprocals
/// and square roots (paper_pair_kernel.cpp), over the nc pairs listed in
/// `col`: what the generic kernel gives to round-off. records: the
/// particles' motion records (ParticleRecords, fill_records()).
void paper_pair_kernel_avx512(const contact::PaperParams& law, std::size_t nc, double dt,
                              const double* records, const std::uint32_t* bi,
                              const std::uint32_t* bj, const PairColumns& col,
                              const ReactionColumns& reaction);
#endif

/// Particles [i0, i1)'s records (ForceWorkspace::records()).
void fill_records(const Particles& p, const ParticleRecords& r, std::uint32_t i0, std::uint32_t i1);

/// The force pass's pair kernel for the law `law` holds, over the nc pairs
/// listed in b: the results in b.pair's out columns, the reactions in
/// `reactions` (rows 0 .. nc-1).
void run_pair_kernel(const contact::ContactLaw& law, const Particles& p, std::size_t nc, double dt,
                     ForceWorkspace::Block& b, const ReactionColumns& reactions);

/// The generic pair kernel (the law inlined in a loop the compiler
/// vectorises, IEEE operations: each pair's results are the scalar law's)
/// for the law `law` holds, even where the force pass has a kernel of its
/// own for it: the reference of that kernel's tests.
void run_pair_kernel_generic(const contact::ContactLaw& law, const Particles& p, std::size_t nc,
                             double dt, ForceWorkspace::Block& b, const ReactionColumns& reactions);

/// The force pass's wall kernel for the law `law` holds, over the nw wall
/// contacts listed in b: the results in b.wall's out columns.
void run_wall_kernel(const contact::ContactLaw& law, const Particles& p, std::size_t nw, double dt,
                     ForceWorkspace::Block& b);

}  // namespace demix::detail
