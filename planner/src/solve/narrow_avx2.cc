#include "narrow.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SOMAPLAN_HAVE_AVX2_PATH 1
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <bit>

namespace somaplan::detail {

#ifdef SOMAPLAN_HAVE_AVX2_PATH

namespace {

// For each 4-bit set of fitting lanes, the permutations that move those lanes to the front in
// order: 64-bit masks as pairs of 32-bit words (vpermd), 32-bit ids as bytes (pshufb).
struct CompressTables {
  alignas(32) std::array<std::array<int32_t, 8>, 16> masks{};
  alignas(16) std::array<std::array<int8_t, 16>, 16> ids{};
  CompressTables() {
    for (int fit = 0; fit < 16; ++fit) {
      int to = 0;
      for (int lane = 0; lane < 4; ++lane) {
        if (!(fit >> lane & 1)) continue;
        masks[fit][2 * to] = 2 * lane;
        masks[fit][2 * to + 1] = 2 * lane + 1;
        for (int b = 0; b < 4; ++b) ids[fit][4 * to + b] = static_cast<int8_t>(4 * lane + b);
        ++to;
      }
    }
  }
};

const CompressTables& tables() {
  static const CompressTables t;
  return t;
}

}  // namespace

bool avx2_available() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

bool columns_available() {
  static const bool yes =
      avx2_available() && __builtin_cpu_supports("popcnt") && __builtin_cpu_supports("bmi");
  return yes;
}

// Lanes [0, valid) of a group of four: the last group of a range is masked rather than finished
// by a scalar loop (the ranges are short: one kind's live placements, often a few dozen).
static inline __attribute__((target("avx2"))) __m256i first_lanes(uint32_t valid) {
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(static_cast<long long>(valid)),
                            _mm256_setr_epi64x(0, 1, 2, 3));
}

// One group of four entries of narrow_kinds_avx2 (lanes outside `valid` count as misses).
static inline __attribute__((target("avx2,popcnt"), always_inline)) uint32_t narrow_group(
    const uint64_t* masks, const uint32_t* ids, uint32_t i, __m256i occ, __m256i valid,
    const CompressTables& t, uint64_t* out, uint32_t* out_ids, uint32_t n, __m256i& cov) {
  const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(masks + i));
  const __m256i fits =
      _mm256_and_si256(_mm256_cmpeq_epi64(_mm256_and_si256(m, occ), _mm256_setzero_si256()), valid);
  const int fit = _mm256_movemask_pd(_mm256_castsi256_pd(fits));
  cov = _mm256_or_si256(cov, _mm256_and_si256(m, fits));
  const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.masks[fit].data()));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + n), _mm256_permutevar8x32_epi32(m, perm));
  const __m128i id = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ids + i));
  const __m128i shuffle = _mm_load_si128(reinterpret_cast<const __m128i*>(t.ids[fit].data()));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out_ids + n), _mm_shuffle_epi8(id, shuffle));
  return n + static_cast<uint32_t>(std::popcount(static_cast<unsigned>(fit)));
}

__attribute__((target("avx2,popcnt"))) int narrow_kinds_avx2(
    const uint64_t* masks, const uint32_t* ids, const uint32_t* begin, const uint32_t* floor,
    const int* remaining, int kinds, uint64_t occupied, uint64_t* out, uint32_t* out_ids,
    uint32_t* out_begin, uint64_t* cover, uint64_t* tried) {
  const CompressTables& t = tables();
  const __m256i occ = _mm256_set1_epi64x(static_cast<long long>(occupied));
  const __m256i zero = _mm256_setzero_si256();
  __m256i cov = zero;
  uint32_t n = 0;
  uint64_t read = 0;
  int k = 0;
  for (; k < kinds; ++k) {
    out_begin[k] = n;
    if (remaining[k] == 0) continue;
    uint32_t i = begin[k];
    const uint32_t e = begin[k + 1];
    if (floor[k] != 0) {
      i = static_cast<uint32_t>(std::lower_bound(ids + i, ids + e, floor[k]) - ids);
    }
    read += e - i;
    // Whole groups, then the masked last one: no test for the tail in the loop.
    for (const uint32_t whole = i + ((e - i) & ~3u); i < whole; i += 4) {
      n = narrow_group(masks, ids, i, occ, _mm256_set1_epi64x(-1), t, out, out_ids, n, cov);
    }
    if (i < e) n = narrow_group(masks, ids, i, occ, first_lanes(e - i), t, out, out_ids, n, cov);
    if (n - out_begin[k] < static_cast<uint32_t>(remaining[k])) break;
  }
  if (k == kinds) out_begin[kinds] = n;
  *tried += read;
  const __m128i c2 = _mm_or_si128(_mm256_castsi256_si128(cov), _mm256_extracti128_si256(cov, 1));
  *cover |= static_cast<uint64_t>(_mm_cvtsi128_si64(c2)) |
            static_cast<uint64_t>(_mm_extract_epi64(c2, 1));
  return k;
}

__attribute__((target("avx2,popcnt"))) uint32_t covering_sparse_avx2(const uint64_t* masks,
                                                                     uint32_t n, int bit,
                                                                     uint32_t* out) {
  // The mask's 64 bits as the intrinsic's signed type: a same-width reinterpretation.
  // NOLINTNEXTLINE(bugprone-misplaced-widening-cast)
  const __m256i probe = _mm256_set1_epi64x(static_cast<long long>(uint64_t{1} << bit));
  uint32_t found = 0;
  for (uint32_t i = 0; i < n; i += 4) {
    const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(masks + i));
    if (_mm256_testz_si256(m, probe)) continue;  // the usual case: no child in this group
    const int hit = _mm256_movemask_pd(
        _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(m, probe), probe)));
    for (int lane = 0; lane < 4; ++lane) {
      if ((hit >> lane & 1) && i + lane < n) out[found++] = i + static_cast<uint32_t>(lane);
    }
  }
  return found;
}

__attribute__((target("avx2,popcnt"))) void count_cover_avx2(const uint64_t* masks, uint32_t n,
                                                             uint64_t out[kCountSlices + 1]) {
  // Four independent counters, one per lane, added together at the end.
  __m256i c[kCountSlices], sat = _mm256_setzero_si256();
  for (__m256i& v : c) v = _mm256_setzero_si256();
  for (uint32_t i = 0; i < n; i += 4) {
    __m256i carry = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(masks + i));
    if (n - i < 4) carry = _mm256_and_si256(carry, first_lanes(n - i));
    for (__m256i& v : c) {
      const __m256i next = _mm256_and_si256(v, carry);
      v = _mm256_xor_si256(v, carry);
      carry = next;
    }
    sat = _mm256_or_si256(sat, carry);
  }
  alignas(32) uint64_t l[kCountSlices + 1][4];
  for (int s = 0; s < kCountSlices; ++s) {
    _mm256_store_si256(reinterpret_cast<__m256i*>(l[s]), c[s]);
  }
  _mm256_store_si256(reinterpret_cast<__m256i*>(l[kCountSlices]), sat);
  uint64_t total[kCountSlices + 1];
  for (int s = 0; s <= kCountSlices; ++s) total[s] = l[s][0];
  for (int lane = 1; lane < 4; ++lane) {
    uint64_t part[kCountSlices + 1];
    for (int s = 0; s <= kCountSlices; ++s) part[s] = l[s][lane];
    add_sliced(total, part);
  }
  for (int s = 0; s <= kCountSlices; ++s) out[s] = total[s];
}

// One round of the 64 x 64 bit transpose below on rows held four to a register: rows k and
// k + j (j >= 4, so registers g and g + j / 4) swap the off-diagonal halves of their 2j x 2j
// block.
template <int j>
static inline __attribute__((target("avx2"), always_inline)) void transpose_round(__m256i* r,
                                                                                  uint64_t half) {
  const __m256i m = _mm256_set1_epi64x(static_cast<long long>(half));
  constexpr int d = j / 4;
#pragma GCC unroll 16
  for (int g = 0; g < 16; ++g) {
    if (g & d) continue;
    const __m256i t = _mm256_and_si256(_mm256_xor_si256(_mm256_srli_epi64(r[g], j), r[g + d]), m);
    r[g + d] = _mm256_xor_si256(r[g + d], t);
    r[g] = _mm256_xor_si256(r[g], _mm256_slli_epi64(t, j));
  }
}

// A 64 x 64 bit matrix transposed (in[r] bit c becomes out[c] bit r): six rounds, each swapping
// the off-diagonal halves of every 2j x 2j block (Hacker's Delight, 7-3). Rounds with j >= 4
// pair whole registers; j = 2 and 1 pair lanes inside one register.
static inline __attribute__((target("avx2"), always_inline)) void transpose64(const uint64_t* in,
                                                                              uint64_t* out) {
  __m256i r[16];
#pragma GCC unroll 16
  for (int g = 0; g < 16; ++g) r[g] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in) + g);
  transpose_round<32>(r, 0x00000000FFFFFFFFull);
  transpose_round<16>(r, 0x0000FFFF0000FFFFull);
  transpose_round<8>(r, 0x00FF00FF00FF00FFull);
  transpose_round<4>(r, 0x0F0F0F0F0F0F0F0Full);
  const __m256i m2 = _mm256_set1_epi64x(0x3333333333333333ll);
  const __m256i m1 = _mm256_set1_epi64x(0x5555555555555555ll);
#pragma GCC unroll 16
  for (int g = 0; g < 16; ++g) {
    __m256i x = r[g];
    // j = 2: lanes (0, 2) and (1, 3); the low rows are lanes 0 and 1.
    __m256i y = _mm256_permute4x64_epi64(x, 0x4E);
    __m256i lo = _mm256_blend_epi32(x, y, 0xF0), hi = _mm256_blend_epi32(y, x, 0xF0);
    __m256i t = _mm256_and_si256(_mm256_xor_si256(_mm256_srli_epi64(lo, 2), hi), m2);
    x = _mm256_xor_si256(x, _mm256_blend_epi32(_mm256_slli_epi64(t, 2), t, 0xF0));
    // j = 1: lanes (0, 1) and (2, 3); the low rows are lanes 0 and 2.
    y = _mm256_permute4x64_epi64(x, 0xB1);
    lo = _mm256_blend_epi32(x, y, 0xCC);
    hi = _mm256_blend_epi32(y, x, 0xCC);
    t = _mm256_and_si256(_mm256_xor_si256(_mm256_srli_epi64(lo, 1), hi), m1);
    x = _mm256_xor_si256(x, _mm256_blend_epi32(_mm256_slli_epi64(t, 1), t, 0xCC));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out) + g, x);
  }
}

__attribute__((target("avx2"))) void transpose_columns_avx2(const uint64_t* masks, uint32_t n,
                                                            uint64_t* col) {
  alignas(32) uint64_t rows[64], cols[64];
  for (uint32_t w = 0; 64 * w < n; ++w) {
    const uint32_t here = std::min<uint32_t>(64, n - 64 * w);
    std::copy(masks + 64 * w, masks + 64 * w + here, rows);
    std::fill(rows + here, rows + 64, uint64_t{0});
    transpose64(rows, cols);
    for (int x = 0; x < 64; ++x) col[x * kColumnWords + w] = cols[x];
  }
}

#else

bool columns_available() {
  return false;
}

void transpose_columns_avx2(const uint64_t*, uint32_t, uint64_t*) {}  // never called (no AVX2)

bool avx2_available() {
  return false;
}

void count_cover_avx2(const uint64_t*, uint32_t, uint64_t out[kCountSlices + 1]) {
  for (int s = 0; s <= kCountSlices; ++s) out[s] = 0;  // never called: avx2_available() is false
}

int narrow_kinds_avx2(const uint64_t*, const uint32_t*, const uint32_t*, const uint32_t*,
                      const int*, int kinds, uint64_t, uint64_t*, uint32_t*, uint32_t*, uint64_t*,
                      uint64_t*) {
  return kinds;  // never called: avx2_available() is false
}

uint32_t covering_sparse_avx2(const uint64_t*, uint32_t, int, uint32_t*) {
  return 0;  // never called: avx2_available() is false
}

#endif

}  // namespace somaplan::detail
