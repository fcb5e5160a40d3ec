#pragma once
/// @file
/// Knowledge states: the four PKS databases over a grounded Task, packed into bits.
///
/// Per fluent atom p: Kf holds "p known true", "p known false" or nothing (no closed-world
/// assumption); Kw may hold p ("whether p will be known at run time"). Per function term t:
/// Kf holds its known value (an ObjectId) or nothing; Kv may hold t. Per Kx set of the task:
/// whether it is still in force (world-changing effects on its atoms retire it). Layout: one bit
/// vector [known | true | kw | kv | kx] plus one int32 value per term; hashing and equality are
/// over exactly these words, so two states are equal iff their databases are equal.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "knowledge/task.h"

namespace kvp::knowledge {

enum class Truth : uint8_t { kUnknown, kTrue, kFalse };

class KnowledgeState {
 public:
  KnowledgeState() = default;
  KnowledgeState(int num_atoms, int num_terms, int num_kx);

  Truth kf(AtomId a) const {
    if (!bit(a)) return Truth::kUnknown;
    return bit(na_ + a) ? Truth::kTrue : Truth::kFalse;
  }
  void set_kf(AtomId a, Truth t) {
    set_bit(a, t != Truth::kUnknown);
    set_bit(na_ + a, t == Truth::kTrue);
  }
  /// Raw Kw database entry (see semantics.h for the Kw query, which also counts Kf).
  bool kw(AtomId a) const { return bit(2 * na_ + a); }
  void set_kw(AtomId a, bool v) { set_bit(2 * na_ + a, v); }
  /// Known value of `t`, or kNoObject.
  ObjectId value(TermId t) const { return values_[t]; }
  void set_value(TermId t, ObjectId v) { values_[t] = v; }
  bool kv(TermId t) const { return bit(3 * na_ + t); }
  void set_kv(TermId t, bool v) { set_bit(3 * na_ + t, v); }
  bool kx_active(int i) const { return bit(3 * na_ + nt_ + i); }
  void set_kx_active(int i, bool v) { set_bit(3 * na_ + nt_ + i, v); }

  /// Atoms 64k .. 64k + 63 known true, one bit each (atom 64k + i is bit i); k < (na + 63) / 64.
  uint64_t known_true_word(int k) const {
    const int lo = 64 * k;
    uint64_t known = bits_[k];
    if (na_ - lo < 64) known &= (uint64_t{1} << (na_ - lo)) - 1;  // no bits past the atoms
    return known & word_at(na_ + lo);
  }

  int num_atoms() const { return na_; }
  int num_terms() const { return nt_; }
  size_t hash() const;
  /// Heap bytes plus the object itself.
  size_t memory_bytes() const {
    return sizeof(*this) + bits_.capacity() * sizeof(uint64_t) +
           values_.capacity() * sizeof(ObjectId);
  }
  friend bool operator==(const KnowledgeState& a, const KnowledgeState& b) {
    return a.bits_ == b.bits_ && a.values_ == b.values_;
  }

 private:
  bool bit(int i) const { return (bits_[i >> 6] >> (i & 63)) & 1u; }
  // The 64 bits from bit i on (bits past the vector's end read as 0).
  uint64_t word_at(int i) const {
    const size_t w = static_cast<size_t>(i >> 6);
    const int off = i & 63;
    uint64_t v = bits_[w] >> off;
    if (off != 0 && w + 1 < bits_.size()) v |= bits_[w + 1] << (64 - off);
    return v;
  }
  void set_bit(int i, bool v) {
    uint64_t m = uint64_t{1} << (i & 63);
    if (v)
      bits_[i >> 6] |= m;
    else
      bits_[i >> 6] &= ~m;
  }
  int na_ = 0;
  int nt_ = 0;
  std::vector<uint64_t> bits_;
  std::vector<ObjectId> values_;
};

struct StateHash {
  size_t operator()(const KnowledgeState& s) const { return s.hash(); }
};

}  // namespace kvp::knowledge
