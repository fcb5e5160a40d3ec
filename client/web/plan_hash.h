#pragma once
// A content hash of a plan revision as kvp-web shows it, and a held plan with its hash.
//
// The server republishes a revision's plan with the same revision number once it has
// dispatched a robot (the robot names filled in), so (request id, revision) does not name one
// picture: kvp-web keys its SVGs and the page's fetches on this hash as well. It covers what
// the picture and the plan JSON show (request id, revision, status, reason, every node but its
// motion, which the page never shows); the stamp and the planning time are left out, so a
// republished identical plan keeps its hash. FNV-1a, 64 bits: a cache key, not a checksum
// against an adversary.

#include <cstdint>
#include <memory>

#include "idl/msg/types.h"

namespace kvp::client::web {

uint64_t plan_hash(const msg::Plan& plan);

/// A stored plan (shared, immutable: readers keep it while the model replaces or drops it)
/// and its plan_hash. `plan` null: not held.
struct HeldPlan {
  std::shared_ptr<const msg::Plan> plan;
  uint64_t hash = 0;
};

}  // namespace kvp::client::web
