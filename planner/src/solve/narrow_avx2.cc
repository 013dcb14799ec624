#include "narrow.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SOMAPLAN_HAVE_AVX2_PATH 1
#include <immintrin.h>
#endif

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

__attribute__((target("avx2,popcnt"))) uint32_t narrow_avx2(const uint64_t* masks,
                                                            const uint32_t* ids, uint32_t begin,
                                                            uint32_t end, uint64_t occupied,
                                                            uint64_t* out, uint32_t* out_ids,
                                                            uint32_t n, uint64_t* cover) {
  const CompressTables& t = tables();
  const __m256i occ = _mm256_set1_epi64x(static_cast<long long>(occupied));
  const __m256i zero = _mm256_setzero_si256();
  __m256i cov = zero;
  uint32_t i = begin;
  for (; i + 4 <= end; i += 4) {
    const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(masks + i));
    const __m256i fits = _mm256_cmpeq_epi64(_mm256_and_si256(m, occ), zero);
    const int fit = _mm256_movemask_pd(_mm256_castsi256_pd(fits));
    cov = _mm256_or_si256(cov, _mm256_and_si256(m, fits));
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.masks[fit].data()));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + n), _mm256_permutevar8x32_epi32(m, perm));
    const __m128i id = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ids + i));
    const __m128i shuffle = _mm_load_si128(reinterpret_cast<const __m128i*>(t.ids[fit].data()));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out_ids + n), _mm_shuffle_epi8(id, shuffle));
    n += static_cast<uint32_t>(std::popcount(static_cast<unsigned>(fit)));
  }
  alignas(32) uint64_t lanes[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), cov);
  uint64_t c = *cover | lanes[0] | lanes[1] | lanes[2] | lanes[3];
  for (; i < end; ++i) {  // the tail, as the scalar loop does it
    const uint64_t m = masks[i];
    const bool fit = (m & occupied) == 0;
    out[n] = m;
    out_ids[n] = ids[i];
    c |= m & (uint64_t{0} - static_cast<uint64_t>(fit));
    n += fit;
  }
  *cover = c;
  return n;
}

__attribute__((target("avx2,popcnt"))) void count_cover_avx2(const uint64_t* masks, uint32_t n,
                                                             uint64_t out[4]) {
  // Four independent counters, one per lane, added together at the end.
  __m256i c0 = _mm256_setzero_si256(), c1 = c0, c2 = c0, sat = c0;
  uint32_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(masks + i));
    const __m256i k0 = _mm256_and_si256(c0, m);
    c0 = _mm256_xor_si256(c0, m);
    const __m256i k1 = _mm256_and_si256(c1, k0);
    c1 = _mm256_xor_si256(c1, k0);
    sat = _mm256_or_si256(sat, _mm256_and_si256(c2, k1));
    c2 = _mm256_xor_si256(c2, k1);
  }
  alignas(32) uint64_t l[4][4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(l[0]), c0);
  _mm256_store_si256(reinterpret_cast<__m256i*>(l[1]), c1);
  _mm256_store_si256(reinterpret_cast<__m256i*>(l[2]), c2);
  _mm256_store_si256(reinterpret_cast<__m256i*>(l[3]), sat);
  uint64_t total[4] = {l[0][0], l[1][0], l[2][0], l[3][0]};
  for (int lane = 1; lane < 4; ++lane) {
    const uint64_t part[4] = {l[0][lane], l[1][lane], l[2][lane], l[3][lane]};
    add_sliced(total, part);
  }
  for (; i < n; ++i) {  // the tail, one mask at a time
    const uint64_t one[4] = {masks[i], 0, 0, 0};
    add_sliced(total, one);
  }
  for (int s = 0; s < 4; ++s) out[s] = total[s];
}

#else

bool avx2_available() {
  return false;
}

uint32_t narrow_avx2(const uint64_t*, const uint32_t*, uint32_t, uint32_t, uint64_t, uint64_t*,
                     uint32_t*, uint32_t n, uint64_t*) {
  return n;  // never called: avx2_available() is false
}

void count_cover_avx2(const uint64_t*, uint32_t, uint64_t out[4]) {
  for (int s = 0; s < 4; ++s) out[s] = 0;  // never called: avx2_available() is false
}

#endif

}  // namespace somaplan::detail
