#include "idl/msg/names.h"

#include <array>

namespace kvp::msg {
namespace {

template <class E, size_t N>
std::string_view name_of(E e, const std::array<std::string_view, N>& names) {
  const auto i = static_cast<size_t>(e);
  return i < N ? names[i] : std::string_view("unknown");
}

template <class E, size_t N>
std::optional<E> value_of(std::string_view s, const std::array<std::string_view, N>& names) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == s) return static_cast<E>(i);
  }
  return std::nullopt;
}

constexpr std::array<std::string_view, 8> kRequestStates = {
    "accepted", "planning", "executing", "canceling", "succeeded", "failed", "canceled", "aborted"};
constexpr std::array<std::string_view, 6> kPlanStatuses = {"pending", "solved",  "unsolvable",
                                                           "limit",   "invalid", "canceled"};
constexpr std::array<std::string_view, 5> kNodeStates = {"pending", "active", "done", "failed",
                                                         "skipped"};
constexpr std::array<std::string_view, 3> kNodeKinds = {"action", "goal", "branch"};
constexpr std::array<std::string_view, 4> kRoles = {"none", "base", "arm", "force_sensor"};
constexpr std::array<std::string_view, 3> kOutcomeKinds = {"none", "bool", "value"};

}  // namespace

std::string_view to_string(RequestState s) { return name_of(s, kRequestStates); }
std::string_view to_string(PlanStatus s) { return name_of(s, kPlanStatuses); }
std::string_view to_string(NodeState s) { return name_of(s, kNodeStates); }
std::string_view to_string(NodeKind k) { return name_of(k, kNodeKinds); }
std::string_view to_string(Role r) { return name_of(r, kRoles); }
std::string_view to_string(OutcomeKind k) { return name_of(k, kOutcomeKinds); }

std::optional<PlanStatus> plan_status_from_string(std::string_view s) {
  return value_of<PlanStatus>(s, kPlanStatuses);
}
std::optional<NodeKind> node_kind_from_string(std::string_view s) {
  return value_of<NodeKind>(s, kNodeKinds);
}
std::optional<Role> role_from_string(std::string_view s) { return value_of<Role>(s, kRoles); }
std::optional<OutcomeKind> outcome_kind_from_string(std::string_view s) {
  return value_of<OutcomeKind>(s, kOutcomeKinds);
}

std::string outcome_label(const Outcome& o) {
  switch (o.kind) {
    case OutcomeKind::kNone:
      return "";
    case OutcomeKind::kBool:
      return o.flag ? "true" : "false";
    case OutcomeKind::kValue:
      return o.value;
  }
  return "";
}

}  // namespace kvp::msg
