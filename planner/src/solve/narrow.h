// Narrowing a one-word live list with AVX2 (the live search's inner loop, solver.cc): the
// placements of masks[begin, end) that miss `occupied` are copied, mask and id, to out[n...],
// and their union is ORed into *cover. Returns the new n.
//
// Private to the solver. Built with __attribute__((target("avx2"))) so the binary runs on any
// x86-64; call it only when avx2_available(). Elsewhere (other CPUs, other architectures) the
// solver uses its scalar loop, which gives the same lists.
#pragma once

#include <cstdint>

namespace somaplan::detail {

// True when this build has the AVX2 path and the CPU it runs on supports it.
bool avx2_available();

// Writes in groups of four, so it may write up to three entries past the returned n; out and
// out_ids need room for as many entries as masks has (never more than end are written, since
// an entry is never written past the input it came from).
uint32_t narrow_avx2(const uint64_t* masks, const uint32_t* ids, uint32_t begin, uint32_t end,
                     uint64_t occupied, uint64_t* out, uint32_t* out_ids, uint32_t n,
                     uint64_t* cover);

// The number of masks[0, n) covering each bit, in bit slices: count = c0 + 2 c1 + 4 c2, or 8
// and more where sat is set (then c0..c2 are meaningless). out = {c0, c1, c2, sat}.
void count_cover_avx2(const uint64_t* masks, uint32_t n, uint64_t out[4]);

// Adds two bit-sliced counts as count_cover_avx2 writes them (saturating at 8).
inline void add_sliced(uint64_t a[4], const uint64_t b[4]) {
  const uint64_t s0 = a[0] ^ b[0], k0 = a[0] & b[0];
  const uint64_t x1 = a[1] ^ b[1], s1 = x1 ^ k0, k1 = (a[1] & b[1]) | (k0 & x1);
  const uint64_t x2 = a[2] ^ b[2], s2 = x2 ^ k1, k2 = (a[2] & b[2]) | (k1 & x2);
  a[0] = s0;
  a[1] = s1;
  a[2] = s2;
  a[3] |= b[3] | k2;
}

}  // namespace somaplan::detail
