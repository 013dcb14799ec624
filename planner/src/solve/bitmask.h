// A fixed-width set of cubicle indices, W 64-bit words: the solver's board representation.
// Plain value type; every operation is a loop over W words the compiler unrolls.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace somaplan::detail {

template <int W>
struct Bitmask {
  std::array<uint64_t, W> w{};

  static constexpr int kBits = 64 * W;

  void set(int i) { w[i >> 6] |= uint64_t{1} << (i & 63); }
  bool test(int i) const { return w[i >> 6] >> (i & 63) & 1; }

  bool any() const {
    uint64_t acc = 0;
    for (int k = 0; k < W; ++k) acc |= w[k];
    return acc != 0;
  }
  bool intersects(const Bitmask& o) const {
    uint64_t acc = 0;
    for (int k = 0; k < W; ++k) acc |= w[k] & o.w[k];
    return acc != 0;
  }
  int count() const {
    int n = 0;
    for (int k = 0; k < W; ++k) n += std::popcount(w[k]);
    return n;
  }
  // Index of the lowest set bit; the mask must not be empty.
  int lowest() const {
    for (int k = 0; k < W; ++k) {
      if (w[k]) return 64 * k + std::countr_zero(w[k]);
    }
    return kBits;
  }
  // Index of the lowest clear bit below limit, or limit if none.
  int lowest_clear(int limit) const {
    for (int k = 0; k < W; ++k) {
      if (~w[k]) {
        int i = 64 * k + std::countr_zero(~w[k]);
        return i < limit ? i : limit;
      }
    }
    return limit;
  }
  Bitmask& operator|=(const Bitmask& o) {
    for (int k = 0; k < W; ++k) w[k] |= o.w[k];
    return *this;
  }
  Bitmask& operator^=(const Bitmask& o) {
    for (int k = 0; k < W; ++k) w[k] ^= o.w[k];
    return *this;
  }
  friend Bitmask operator|(Bitmask a, const Bitmask& b) { return a |= b; }
  friend Bitmask operator&(Bitmask a, const Bitmask& b) {
    for (int k = 0; k < W; ++k) a.w[k] &= b.w[k];
    return a;
  }
  Bitmask and_not(const Bitmask& o) const {
    Bitmask r;
    for (int k = 0; k < W; ++k) r.w[k] = w[k] & ~o.w[k];
    return r;
  }
  // This mask when keep, else the empty one, without a branch: the live-list narrowing runs it
  // for every placement, and whether a placement fits is not predictable.
  Bitmask kept_if(bool keep) const {
    const uint64_t all = uint64_t{0} - static_cast<uint64_t>(keep);
    Bitmask r;
    for (int k = 0; k < W; ++k) r.w[k] = w[k] & all;
    return r;
  }
  friend bool operator==(const Bitmask&, const Bitmask&) = default;
  friend auto operator<=>(const Bitmask& a, const Bitmask& b) {
    for (int k = W - 1; k >= 0; --k) {
      if (a.w[k] != b.w[k]) return a.w[k] <=> b.w[k];
    }
    return std::strong_ordering::equal;
  }
};

}  // namespace somaplan::detail
