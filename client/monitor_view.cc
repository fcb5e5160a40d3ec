#include "client/monitor_view.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "client/render.h"
#include "idl/msg/names.h"
#include "idl/schema/plan_json.h"

namespace kvp::client {
namespace {

constexpr const char* kReverse = "\x1b[7m";
constexpr const char* kRed = "\x1b[31m";
constexpr const char* kGreen = "\x1b[32m";
constexpr const char* kDim = "\x1b[2m";
constexpr const char* kReset = "\x1b[0m";

bool same_outcome(const msg::Outcome& a, const msg::Outcome& b);

struct FrameWriter {
  const msg::Plan& plan;
  const msg::ExecutionStatus* status;
  const MonitorStyle& style;
  std::map<uint32_t, msg::NodeState> states;  // by step_id
  std::set<uint32_t> active;
  std::map<uint32_t, msg::Outcome> taken;  // by step_id of the sensing node
  std::set<uint32_t> printed;
  std::string out;

  // `skipped`: inside a branch not taken, where a pending node will never run.
  msg::NodeState state_of(const msg::PlanNode& n, bool skipped) const {
    if (active.contains(n.step_id)) return msg::NodeState::kActive;
    auto it = states.find(n.step_id);
    const auto s = it == states.end() ? msg::NodeState::kPending : it->second;
    return skipped && s == msg::NodeState::kPending ? msg::NodeState::kSkipped : s;
  }

  void node_line(const msg::PlanNode& n, int depth, bool skipped) {
    const auto state = state_of(n, skipped);
    std::string text =
        fmt::format("{} {}{}", node_marker(state), std::string(static_cast<size_t>(depth) * 2, ' '),
                    node_text(n, plan.revision));
    if (state == msg::NodeState::kActive) text += "  <== current";
    if (style.color) {
      const char* on = state == msg::NodeState::kActive    ? kReverse
                       : state == msg::NodeState::kFailed  ? kRed
                       : state == msg::NodeState::kDone    ? kGreen
                       : state == msg::NodeState::kSkipped ? kDim
                                                           : "";
      if (*on) text = on + text + kReset;
    }
    out += text + '\n';
  }

  void label_line(const std::string& label, bool was_taken, int depth) {
    std::string text =
        fmt::format("    {}{}:{}", std::string(static_cast<size_t>(depth) * 2, ' '),
                    label.empty() ? "otherwise" : label, was_taken ? " (taken)" : "");
    if (style.color && was_taken) text = std::string(kGreen) + text + kReset;
    out += text + '\n';
  }

  void chain(uint32_t index, int depth, bool skipped) {
    while (index < plan.nodes.size()) {
      const auto& n = plan.nodes[index];
      if (!printed.insert(index).second) {
        out += fmt::format("    {}-> [{}]\n", std::string(static_cast<size_t>(depth) * 2, ' '),
                           schema::step_ref(plan.revision, n.step_id));
        return;
      }
      node_line(n, depth, skipped);
      if (n.kind == msg::NodeKind::kGoal || n.edges.empty()) return;
      if (!is_branching(n)) {
        index = n.edges.front().child;
        continue;
      }
      auto t = taken.find(n.step_id);
      for (const auto& e : n.edges) {
        const bool was_taken = t != taken.end() && same_outcome(t->second, e.outcome);
        label_line(outcome_label(e.outcome), was_taken, depth + 1);
        chain(e.child, depth + 2, skipped || (t != taken.end() && !was_taken));
      }
      return;
    }
  }
};

bool same_outcome(const msg::Outcome& a, const msg::Outcome& b) {
  return a.kind == b.kind && outcome_label(a) == outcome_label(b);
}

std::string progress_bar(float progress, int width) {
  const float p = std::clamp(progress, 0.0f, 1.0f);
  const int filled = static_cast<int>(std::lround(p * static_cast<float>(width)));
  return fmt::format("[{}{}] {:3d}%", std::string(static_cast<size_t>(filled), '#'),
                     std::string(static_cast<size_t>(width - filled), '-'),
                     static_cast<int>(std::lround(p * 100.0f)));
}

}  // namespace

const char* node_marker(msg::NodeState state) {
  switch (state) {
    case msg::NodeState::kPending:
      return "[ ]";
    case msg::NodeState::kActive:
      return "[>]";
    case msg::NodeState::kDone:
      return "[x]";
    case msg::NodeState::kFailed:
      return "[!]";
    case msg::NodeState::kSkipped:
      return "[-]";
  }
  return "[?]";
}

std::string render_monitor_frame(const std::string& request_id, const msg::Plan* plan,
                                 const msg::ExecutionStatus* status, const MonitorStyle& style) {
  std::string out;
  if (status) {
    out += fmt::format("request {}   {}   revision {}   {}\n", request_id, to_string(status->state),
                       status->revision, progress_bar(status->progress, style.progress_width));
    if (!status->reason.empty()) out += fmt::format("reason: {}\n", status->reason);
  } else {
    out += fmt::format("request {}   (no status yet)\n", request_id);
  }
  if (!plan) {
    out += "(no plan yet)\n";
    return out;
  }
  if (plan->status != msg::PlanStatus::kSolved) {
    out += fmt::format("plan revision {}: {}{}\n", plan->revision, to_string(plan->status),
                       plan->reason.empty() ? "" : ": " + plan->reason);
  }
  FrameWriter w{*plan, status, style, {}, {}, {}, {}, {}};
  // Node states only apply to the revision they were reported for.
  if (status && status->revision == plan->revision) {
    for (const auto& n : status->nodes) w.states[n.step_id] = n.state;
    w.active.insert(status->active_steps.begin(), status->active_steps.end());
    // A status lists the branches of every revision: only this revision's name its nodes.
    for (const auto& b : status->branches) {
      if ((b.revision != 0 ? b.revision : status->revision) == plan->revision) {
        w.taken[b.step_id] = b.outcome;
      }
    }
  }
  if (!plan->nodes.empty()) w.chain(0, 0, false);
  out += w.out;
  return out;
}

}  // namespace kvp::client
