#include "client/web/plan_hash.h"

#include <string_view>

namespace kvp::client::web {

namespace {

class Fnv {
 public:
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ull;
  }
  void u64(uint64_t v) { bytes(&v, sizeof v); }
  // Length first, so that ("ab", "c") and ("a", "bc") differ.
  void str(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace

uint64_t plan_hash(const msg::Plan& plan) {
  Fnv f;
  f.str(plan.request_id);
  f.u64(plan.revision);
  f.u64(static_cast<uint64_t>(plan.status));
  f.str(plan.reason);
  f.u64(plan.nodes.size());
  for (const auto& n : plan.nodes) {
    f.u64(n.step_id);
    f.u64(static_cast<uint64_t>(n.kind));
    f.str(n.action);
    f.u64(n.arguments.size());
    for (const auto& a : n.arguments) f.str(a);
    f.str(n.robot_id);
    f.u64(static_cast<uint64_t>(n.role));
    f.str(n.sensed);
    f.u64(n.edges.size());
    for (const auto& e : n.edges) {
      f.u64(e.child);
      f.u64(static_cast<uint64_t>(e.outcome.kind));
      f.u64(e.outcome.flag);
      f.str(e.outcome.value);
    }
  }
  return f.value();
}

}  // namespace kvp::client::web
