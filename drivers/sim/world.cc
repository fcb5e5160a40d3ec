#include "drivers/sim/world.h"

#include <algorithm>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "drivers/role.h"
#include "drivers/sim/effects.h"
#include "idl/msg/time.h"

namespace kvp::drivers::sim {

std::string agent_source(const std::string& robot_id, msg::Role role) {
  return fmt::format("agent/{}/{}", robot_id, role_name(role));
}

World::World(const Scenario& scenario)
    : robots_(scenario.robots), locations_(scenario.locations), faults_(scenario.faults) {
  for (const auto& o : scenario.objects) {
    msg::ObjectState all = o.state;
    auto& hidden = hidden_[o.state.id];
    for (const auto& kv : o.hidden) {
      all.attributes.push_back(kv);
      hidden.insert(kv.key);
    }
    objects_.push_back(std::move(all));
  }
}

msg::WorldState World::state(bool truth) const {
  msg::WorldState w;
  w.source_id = truth ? kTruthSource : kObservableSource;
  w.sequence_number = sequence_;
  w.stamp = msg::now();
  w.robots = robots_;
  w.locations = locations_;
  for (const auto& [source, sequence] : last_report_) w.includes.push_back({source, sequence});
  for (const auto& o : objects_) {
    msg::ObjectState copy = o;
    if (!truth) {
      const auto it = hidden_.find(o.id);
      if (it != hidden_.end()) {
        std::erase_if(copy.attributes, [&](const auto& kv) { return it->second.contains(kv.key); });
      }
    }
    w.objects.push_back(std::move(copy));
  }
  if (truth) {
    for (size_t i = 0; i < faults_.size(); ++i) w.objects.push_back(fault_to_object(faults_[i], i));
  }
  return w;
}

msg::WorldState World::observable() const { return state(false); }
msg::WorldState World::truth() const { return state(true); }

bool World::merge(const msg::WorldState& report) {
  auto& last = last_report_[report.source_id];
  if (report.sequence_number != 0 && report.sequence_number <= last) return false;
  last = report.sequence_number;
  bool changed = false;
  for (const auto& r : report.robots) {
    auto it =
        std::find_if(robots_.begin(), robots_.end(), [&](const auto& x) { return x.id == r.id; });
    if (it == robots_.end()) {
      spdlog::warn("simulator: {} reports unknown robot '{}'", report.source_id, r.id);
      continue;
    }
    const msg::Pose2D from = it->base_pose;
    it->base_pose = r.base_pose;
    // Joints named in the report change; the others keep their values.
    for (size_t i = 0; i < r.joint_names.size() && i < r.joint_positions.size(); ++i) {
      auto j = std::find(it->joint_names.begin(), it->joint_names.end(), r.joint_names[i]);
      if (j == it->joint_names.end()) {
        it->joint_names.push_back(r.joint_names[i]);
        it->joint_positions.push_back(r.joint_positions[i]);
      } else {
        it->joint_positions[static_cast<size_t>(j - it->joint_names.begin())] =
            r.joint_positions[i];
      }
    }
    for (auto& o : objects_) {
      const auto* h = find_attribute(o, kHeldBy);
      if (h && *h == r.id) o.pose = carry(o.pose, from, r.base_pose);
    }
    changed = true;
  }
  for (const auto& c : report.objects) {
    auto it =
        std::find_if(objects_.begin(), objects_.end(), [&](const auto& x) { return x.id == c.id; });
    if (it == objects_.end()) {
      spdlog::warn("simulator: {} reports unknown object '{}'", report.source_id, c.id);
      continue;
    }
    it->pose = c.pose;
    for (const auto& kv : c.attributes) {
      std::erase_if(it->attributes, [&](const auto& a) { return a.key == kv.key; });
      if (!kv.value.empty()) it->attributes.push_back(kv);
    }
    changed = true;
  }
  if (changed) ++sequence_;
  return changed;
}

}  // namespace kvp::drivers::sim
