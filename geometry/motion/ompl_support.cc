#include "geometry/motion/ompl_support.h"

#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

namespace kvp::geometry {

std::string_view to_string(PlannerType type) {
  switch (type) {
    case PlannerType::kRRTConnect:
      return "RRTConnect";
    case PlannerType::kRRT:
      return "RRT";
    case PlannerType::kRRTstar:
      return "RRTstar";
    case PlannerType::kPRM:
      return "PRM";
    case PlannerType::kKPIECE1:
      return "KPIECE1";
    case PlannerType::kBKPIECE1:
      return "BKPIECE1";
    case PlannerType::kLBKPIECE1:
      return "LBKPIECE1";
  }
  return "unknown";
}

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kInvalidStart:
      return "invalid start";
    case PlanStatus::kInvalidGoal:
      return "invalid goal";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kCancelled:
      return "cancelled";
    case PlanStatus::kPlannerFailed:
      return "planner failed";
    case PlanStatus::kSweptVolumeCollision:
      return "swept volume in collision";
  }
  return "unknown";
}

void quiet_ompl_logging() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }

namespace detail {

namespace og = ompl::geometric;
namespace ob = ompl::base;

ob::PlannerPtr make_planner(const ob::SpaceInformationPtr& si, const PlanOptions& options) {
  switch (options.planner) {
    case PlannerType::kRRT: {
      auto p = std::make_shared<og::RRT>(si);
      if (options.range > 0) p->setRange(options.range);
      return p;
    }
    case PlannerType::kRRTstar: {
      auto p = std::make_shared<og::RRTstar>(si);
      if (options.range > 0) p->setRange(options.range);
      return p;
    }
    case PlannerType::kPRM:
      return std::make_shared<og::PRM>(si);
    case PlannerType::kKPIECE1: {
      auto p = std::make_shared<og::KPIECE1>(si);
      if (options.range > 0) p->setRange(options.range);
      return p;
    }
    case PlannerType::kBKPIECE1: {
      auto p = std::make_shared<og::BKPIECE1>(si);
      if (options.range > 0) p->setRange(options.range);
      return p;
    }
    case PlannerType::kLBKPIECE1: {
      auto p = std::make_shared<og::LBKPIECE1>(si);
      if (options.range > 0) p->setRange(options.range);
      return p;
    }
    case PlannerType::kRRTConnect:
      break;
  }
  auto p = std::make_shared<og::RRTConnect>(si);
  if (options.range > 0) p->setRange(options.range);
  return p;
}

ob::PlannerTerminationCondition make_termination(double seconds, const std::atomic<bool>* cancel) {
  auto timed = ob::timedPlannerTerminationCondition(seconds);
  if (cancel == nullptr) return timed;
  return ob::plannerOrTerminationCondition(
      timed, ob::PlannerTerminationCondition([cancel] { return cancel->load(); }));
}

void shortcut(const ob::SpaceInformationPtr& si, og::PathGeometric& path,
              const ob::PlannerTerminationCondition& ptc) {
  // Greedy: from each kept waypoint, jump to the farthest later waypoint joined by a valid
  // straight motion. RRTConnect paths here have a handful of waypoints, so this costs a few
  // motion checks; OMPL's SimpleSetup::simplifySolution (reduceVertices, shortcutPath, B-spline
  // smoothing, repeated until the time limit) cost ~2000 configuration checks and ~20 ms per
  // plan (Katana among boxes, bench median), this ~200 and ~0.6 ms.
  const std::vector<ob::State*>& states = path.getStates();
  const std::size_t n = states.size();
  if (n < 3) return;
  og::PathGeometric shorter(si);
  shorter.append(states[0]);
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t next = i + 1;
    if (!ptc) {
      for (std::size_t j = n - 1; j > i + 1; --j) {
        if (si->checkMotion(states[i], states[j])) {
          next = j;
          break;
        }
      }
    }
    shorter.append(states[next]);
    i = next;
  }
  path = shorter;
}

PlanStatus to_status(ob::PlannerStatus status, bool exact, const std::atomic<bool>* cancel) {
  const bool cancelled = cancel != nullptr && cancel->load();
  switch (static_cast<ob::PlannerStatus::StatusType>(status)) {
    case ob::PlannerStatus::EXACT_SOLUTION:
      if (exact) return PlanStatus::kSolved;
      break;
    case ob::PlannerStatus::INVALID_START:
      return PlanStatus::kInvalidStart;
    case ob::PlannerStatus::INVALID_GOAL:
      return PlanStatus::kInvalidGoal;
    case ob::PlannerStatus::CRASH:
    case ob::PlannerStatus::ABORT:
    case ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE:
      return PlanStatus::kPlannerFailed;
    default:
      break;
  }
  return cancelled ? PlanStatus::kCancelled : PlanStatus::kTimeout;
}

}  // namespace detail
}  // namespace kvp::geometry
