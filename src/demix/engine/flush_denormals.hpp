// FlushDenormals: while it lives, the calling thread's SSE/AVX arithmetic
// treats subnormal numbers (|x| < 2.2e-308) as zero (flush-to-zero and
// denormals-are-zero), and the previous mode comes back on destruction.
//
// Why: a Gear-6 particle in free fall, or at rest, has higher derivatives
// that decay geometrically through the subnormal range, and every operation
// on a subnormal costs a microcode assist (about a hundred cycles). Measured:
// the corrector took twice as long during settling (bench, perf). What it
// changes: values that would be subnormal become zero; they are 1e-292 times
// smaller than anything they are added to (positions, velocities, the
// derivatives of moving particles), so the state is bit-identical in
// practice (the bench scenario, 60 000 steps: particles_final.csv identical).
// Every thread of the engine's parallel regions sets it, so the results do
// not depend on the thread count.
#pragma once

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define DEMIX_HAVE_MXCSR 1
#endif

namespace demix {

class FlushDenormals {
 public:
#ifdef DEMIX_HAVE_MXCSR
  FlushDenormals() : saved_(_mm_getcsr()) {
    _mm_setcsr(saved_ | kFtzDaz);
  }
  ~FlushDenormals() {
    _mm_setcsr(saved_);
  }
#else
  FlushDenormals() = default;
#endif
  FlushDenormals(const FlushDenormals&) = delete;
  FlushDenormals& operator=(const FlushDenormals&) = delete;

 private:
#ifdef DEMIX_HAVE_MXCSR
  static constexpr unsigned kFtzDaz = 0x8040;  // FTZ (bit 15) | DAZ (bit 6)
  unsigned saved_;
#endif
};

}  // namespace demix
