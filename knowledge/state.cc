#include "knowledge/state.h"

namespace kvp::knowledge {

KnowledgeState::KnowledgeState(int num_atoms, int num_terms, int num_kx)
    : na_(num_atoms),
      nt_(num_terms),
      bits_((3 * num_atoms + num_terms + num_kx + 63) / 64 + 1, 0),
      values_(num_terms, kNoObject) {}

size_t KnowledgeState::hash() const {
  // FNV-1a over 64-bit words, then a final avalanche (splitmix64).
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t w) {
    h ^= w;
    h *= 1099511628211ull;
  };
  for (uint64_t w : bits_) mix(w);
  for (ObjectId v : values_) mix(static_cast<uint32_t>(v));
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return static_cast<size_t>(h);
}

}  // namespace kvp::knowledge
