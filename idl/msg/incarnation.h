#pragma once
// Run identities ("incarnations"): a random, non-zero 64-bit id per process run of a server or
// an agent, so that anything keyed by a per-run counter (command ids) is unique across runs.

#include <cstdint>
#include <random>

namespace kvp::msg {

/// A fresh random incarnation (never 0, which the wire reserves for "none").
inline uint64_t random_incarnation() {
  std::random_device rd;
  uint64_t v = 0;
  while (v == 0) v = (static_cast<uint64_t>(rd()) << 32) ^ rd();
  return v;
}

}  // namespace kvp::msg
