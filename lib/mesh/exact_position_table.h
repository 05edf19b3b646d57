#pragma once
// Internal to the mesh stage (read_stl.cpp, weld_vertices.cpp): the one lookup of vertices by
// exactly equal position. Open addressing over indices into the caller's position array,
// grown at half load; no allocation per vertex (std::unordered_map costs one) and O(1)
// expected per lookup, so welding is linear in the vertex count instead of a sort.
//
// Equality is `==` on each coordinate: -0.0 and 0.0 are the same point (the hash sees -0.0
// as 0.0), and a NaN coordinate never equals anything (readers refuse non-finite input).
// Deterministic: the result depends only on the order of the calls, never on the hash.
// P is the point type: Eigen::Vector3d (ExactPositionTable), or Float3 for the binary STL
// reader, which welds the file's float corners before converting them (float -> double is
// exact and one-to-one, so the groups are the same).

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "core/huge_pages.h"
#include "mesh/mesh.h"

namespace st::detail {

using Float3 = std::array<float, 3>;

template <class P>
class ExactPositionTableOf {
 public:
  explicit ExactPositionTableOf(std::size_t expected_vertices) {
    std::size_t cap = 64;
    while (cap < 2 * expected_vertices) cap *= 2;
    slots_ = EmptySlots(cap);
  }

  // The first index (of those recorded before) whose position equals p; `index` itself, now
  // recorded for p, when there is none: the caller must then have p at positions[index]
  // before the next call. hash = Hash(p). A slot keeps the hash's upper half beside the
  // index, so a probe reads the position (a random access) only when that half matches.
  // `positions` is a P array, or anything whose [i] gives a P (the STL reader reads its
  // corners straight from the file's bytes).
  template <class Positions>
  std::uint32_t FindOrAdd(const P& p, std::uint32_t index, const Positions& positions,
                          std::size_t hash) {
    if (2 * (count_ + 1) > slots_.size()) Grow(positions);
    const std::size_t mask = slots_.size() - 1;
    const std::uint64_t tag = static_cast<std::uint64_t>(hash) >> 32 << 32;
    std::size_t h = hash & mask;
    while (true) {
      const std::uint64_t slot = slots_[h];
      if (slot == kEmpty) {
        slots_[h] = tag | index;
        ++count_;
        return index;
      }
      if ((slot & kTagMask) == tag) {
        const auto s = static_cast<std::uint32_t>(slot);
        const auto& q = positions[s];
        if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) return s;
      }
      h = (h + 1) & mask;
    }
  }

  // Which of `parts` threads owns a hash (the parallel welds split their positions by it, so
  // that equal positions meet in one table): the upper 32 bits scaled to [0, parts), a
  // multiply and a shift where `% parts` was a 64-bit division per position and thread.
  // Any function of the hash gives the same groups; parts <= 2^31.
  static std::size_t Part(std::size_t hash, std::size_t parts) {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(hash) >> 32) * parts >> 32);
  }

  // take(i) for every i < n whose hash[i] is `part`'s (Part), in increasing order: a round of
  // indices listed without a branch, then taken (whether an index is this part's is a coin
  // toss, a branch the processor mispredicted half the time: issue 20 session 14).
  template <class H, class Take>
  static void ForEachOfPart(std::size_t n, const H* hash, std::size_t parts, std::size_t part,
                            Take take) {
    constexpr std::size_t kRound = 2048;  // 8 KiB of indices: in the L1 cache
    std::uint32_t mine[kRound];
    for (std::size_t r = 0; r < n; r += kRound) {
      const std::size_t end = std::min(n, r + kRound);
      std::size_t m = 0;
      for (std::size_t i = r; i < end; ++i) {
        mine[m] = static_cast<std::uint32_t>(i);
        m += Part(hash[i], parts) == part;
      }
      for (std::size_t k = 0; k < m; ++k) take(mine[k]);
    }
  }

  // Equal positions have equal hashes (-0.0 hashes as 0.0).
  static std::size_t Hash(const P& p) {
    std::uint64_t h = Bits(p[0]) * 0x9e3779b97f4a7c15ull;
    h ^= Bits(p[1]) + 0x7f4a7c159e3779b9ull + (h << 6) + (h >> 2);
    h ^= Bits(p[2]) + 0x94d049bb133111ebull + (h << 6) + (h >> 2);
    h ^= h >> 31;
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 29;
    return static_cast<std::size_t>(h);
  }

 private:
  // No index is 0xffffffff (callers number fewer vertices), so an all-ones slot is empty.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint64_t kTagMask = 0xffffffff00000000ull;
  static std::uint64_t Bits(double d) { return std::bit_cast<std::uint64_t>(d + 0.0); }  // -0 → 0
  static std::uint64_t Bits(float f) { return std::bit_cast<std::uint32_t>(f + 0.0f); }
  template <class Positions>
  void Grow(const Positions& positions) {
    std::vector<std::uint64_t> old = EmptySlots(slots_.size() * 2);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (std::uint64_t slot : old) {
      if (slot == kEmpty) continue;
      std::size_t h = Hash(positions[static_cast<std::uint32_t>(slot)]) & mask;
      while (slots_[h] != kEmpty) h = (h + 1) & mask;
      slots_[h] = slot;
    }
  }
  // n empty slots, on transparent huge pages where the table is large (core/huge_pages.h).
  static std::vector<std::uint64_t> EmptySlots(std::size_t n) {
    std::vector<std::uint64_t> v;
    v.reserve(n);
    AdviseHugePages(v.data(), n * sizeof(std::uint64_t));
    v.assign(n, kEmpty);
    return v;
  }
  std::vector<std::uint64_t> slots_;
  std::size_t count_ = 0;
};

using ExactPositionTable = ExactPositionTableOf<Eigen::Vector3d>;

// The binary STL reader's table (issue 20 session 14): ExactPositionTableOf<Float3>'s lookup
// with each slot holding the position's bits beside its index (16 bytes), so that a probe
// compares the slot it has read instead of reading the corner from the file (a second random
// access per corner, and the corner's address from its number). Equality is of the bits
// (with -0.0 already taken as 0.0 by the caller): the same as `==` for finite coordinates,
// the only ones whose weld is used (the reader refuses a file with any other).
class ExactFloat3Table {
 public:
  explicit ExactFloat3Table(std::size_t expected_vertices) {
    std::size_t cap = 64;
    while (cap < 2 * expected_vertices) cap *= 2;
    slots_.reserve(cap);
    AdviseHugePages(slots_.data(), cap * sizeof(Slot));  // before the first write, as above
    slots_.assign(cap, Slot{});
  }

  // ExactPositionTableOf::FindOrAdd without the positions: hash = Hash(p).
  std::uint32_t FindOrAdd(const Float3& p, std::uint32_t index, std::size_t hash) {
    if (2 * (count_ + 1) > slots_.size()) Grow();
    const Slot key = Key(p, index);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t h = hash & mask;; h = (h + 1) & mask) {
      Slot& s = slots_[h];
      if (s.index == kEmpty) {
        s = key;
        ++count_;
        return index;
      }
      if (s.xy == key.xy && s.z == key.z) return s.index;
    }
  }

  static std::size_t Hash(const Float3& p) { return ExactPositionTableOf<Float3>::Hash(p); }

 private:
  static constexpr std::uint32_t kEmpty = ~std::uint32_t{0};  // no index is (as above)
  struct Slot {
    std::uint64_t xy = 0;
    std::uint32_t z = 0;
    std::uint32_t index = kEmpty;
  };
  static Slot Key(const Float3& p, std::uint32_t index) {
    return {std::uint64_t{std::bit_cast<std::uint32_t>(p[0])} |
                std::uint64_t{std::bit_cast<std::uint32_t>(p[1])} << 32,
            std::bit_cast<std::uint32_t>(p[2]), index};
  }
  static Float3 Position(const Slot& s) {
    return {std::bit_cast<float>(static_cast<std::uint32_t>(s.xy)),
            std::bit_cast<float>(static_cast<std::uint32_t>(s.xy >> 32)),
            std::bit_cast<float>(s.z)};
  }
  void Grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.index == kEmpty) continue;
      std::size_t h = Hash(Position(s)) & mask;
      while (slots_[h].index != kEmpty) h = (h + 1) & mask;
      slots_[h] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t count_ = 0;
};

}  // namespace st::detail
