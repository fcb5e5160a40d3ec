#include "server/engine/dispatch.h"

#include <cmath>
#include <limits>

namespace kvp::server::dispatch {

Cost cost_of(const Candidate& c) {
  Cost cost;
  cost.not_idle = !free_now(c);
  cost.queue = (c.busy ? 1 : 0) + c.ahead;
  cost.no_distance = !c.distance.has_value();
  cost.distance = c.distance.value_or(0.0);
  cost.robot_id = c.robot_id;
  return cost;
}

std::optional<size_t> choose(std::span<const Candidate> candidates, std::optional<size_t> current) {
  std::optional<size_t> best;
  std::optional<Cost> best_cost;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (!candidates[i].able) continue;
    Cost cost = cost_of(candidates[i]);
    if (!best_cost || cost < *best_cost) {
      best = i;
      best_cost = std::move(cost);
    }
  }
  if (!best || !current || *current >= candidates.size() || !candidates[*current].able) {
    return best;
  }
  // Stay unless strictly cheaper elsewhere: compare without the robot id, which only breaks
  // ties for a newcomer.
  auto stay = cost_of(candidates[*current]);
  stay.robot_id = best_cost->robot_id;
  return *best_cost < stay ? best : current;
}

std::optional<double> nearest_distance(double base_x, double base_y,
                                       std::span<const std::pair<double, double>> objects) {
  if (objects.empty()) return std::nullopt;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [x, y] : objects) best = std::min(best, std::hypot(x - base_x, y - base_y));
  return best;
}

}  // namespace kvp::server::dispatch
