// The live search's inner loops for one-word boards with AVX2 (solver.cc): narrowing a live
// list, collecting a node's children, counting the live placements over each cubicle.
//
// Private to the solver. Built with __attribute__((target("avx2"))) so the binary runs on any
// x86-64; call it only when avx2_available(). Elsewhere (other CPUs, other architectures) the
// solver uses its scalar loop, which gives the same lists.
#pragma once

#include <cstdint>

namespace somaplan::detail {

// True when this build has the AVX2 path and the CPU it runs on supports it.
bool avx2_available();
// ... and POPCNT and BMI1 too (the bit-column search is compiled for all three).
bool columns_available();

// A whole live list narrowed in one call (narrow() in solver.cc, for one-word boards): kind k
// is entries [begin[k], begin[k+1]) of masks and ids, ascending ids within a kind; a kind with
// remaining[k] == 0 is skipped, and entries with ids below floor[k] are not read. The entries
// that miss `occupied` are copied to out and out_ids, out_begin[k] is set to kind k's first,
// and their union is ORed into *cover. Returns kinds when every kind kept at least remaining[k]
// entries; otherwise the first kind that did not (a dead part), and the narrowing stops there
// (later kinds unread, out_begin from that kind on unset). *tried is increased by the entries
// read. It works in groups of four: it reads up to three entries past a kind's end (masks and
// ids need that much room; they are ignored) and may write up to three entries past the last
// one kept (out and out_ids need room for begin[kinds] + 3 entries).
int narrow_kinds_avx2(const uint64_t* masks, const uint32_t* ids, const uint32_t* begin,
                      const uint32_t* floor, const int* remaining, int kinds, uint64_t occupied,
                      uint64_t* out, uint32_t* out_ids, uint32_t* out_begin, uint64_t* cover,
                      uint64_t* tried);

// The indices i in [0, n) whose masks[i] has `bit` set, appended to out[0...] in increasing
// order; returns how many. For the few children of a node in a long list: a branch per group
// of four that is rarely taken, rather than a compacting store per group. Reads up to three
// masks past n (ignored); writes only the indices it returns.
uint32_t covering_sparse_avx2(const uint64_t* masks, uint32_t n, int bit, uint32_t* out);

// Cover counts are exact below kCountCap: the branching rule compares them, and above a dozen
// or so options the choice matters little (ties go to the static order).
constexpr int kCountSlices = 4;
constexpr int kCountCap = 1 << kCountSlices;

// The number of masks[0, n) covering each bit, in bit slices: count = sum of 2^s out[s], or
// kCountCap and more where out[kCountSlices] (sat) is set (then the slices are meaningless).
// Reads up to three masks past n (ignored), as narrow_kinds_avx2 does.
void count_cover_avx2(const uint64_t* masks, uint32_t n, uint64_t out[kCountSlices + 1]);

// Bit columns (solver.cc): a live list of n <= kColumnEntries placements, transposed once.
// col[x * kColumnWords + w] gets bit j set when masks[64 w + j] (j < n - 64 w) covers cubicle x,
// for the words w < ceil(n / 64); later words are left as they were (the caller masks them).
// Reads only masks[0, n). Requires avx2_available().
constexpr int kColumnWords = 12;
constexpr uint32_t kColumnEntries = 64 * kColumnWords;
void transpose_columns_avx2(const uint64_t* masks, uint32_t n, uint64_t* col);

// Adds two bit-sliced counts as count_cover_avx2 writes them (saturating at kCountCap).
inline void add_sliced(uint64_t a[kCountSlices + 1], const uint64_t b[kCountSlices + 1]) {
  uint64_t carry = 0;
  for (int s = 0; s < kCountSlices; ++s) {
    const uint64_t x = a[s] ^ b[s];
    const uint64_t next = (a[s] & b[s]) | (carry & x);
    a[s] = x ^ carry;
    carry = next;
  }
  a[kCountSlices] |= b[kCountSlices] | carry;
}

}  // namespace somaplan::detail
