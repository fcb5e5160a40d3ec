#include "geometry/motion/ompl_support.h"

#include "geometry/motion/ompl_logging.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <boost/math/constants/constants.hpp>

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

void quiet_ompl_logging() { route_ompl_messages(); }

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

namespace {

// Uniform sampling with its own locally seeded RNG, for the two spaces the planners use
// (R^n for the arm, SE(2) for the base). The default samplers draw from seeds of OMPL's
// process-wide generator, so their sequence depends on every OMPL call made before.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  ~SeededSampler() override {
    if (scratch_ != nullptr) space_->freeState(scratch_);
  }
  SeededSampler(const SeededSampler&) = delete;
  SeededSampler& operator=(const SeededSampler&) = delete;
  void sampleUniform(ob::State* state) override {
    if (const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(space_)) {
      auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
      const auto& b = rv->getBounds();
      for (unsigned i = 0; i < rv->getDimension(); ++i) {
        values[i] = rng_.uniformReal(b.low[i], b.high[i]);
      }
      return;
    }
    const auto* se2 = static_cast<const ob::SE2StateSpace*>(space_);
    const auto& b = se2->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]));
    s->setYaw(rng_.uniformReal(-boost::math::constants::pi<double>(),
                               boost::math::constants::pi<double>()));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    // Uniform in the box of half-width `distance` around `near`, clamped to the bounds.
    sampleUniform(state);
    space_->copyState(scratch(), near);
    interpolate_toward(state, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    sampleUniformNear(state, mean, stdDev);
  }

 private:
  ob::State* scratch() {
    if (scratch_ == nullptr) scratch_ = space_->allocState();
    return scratch_;
  }
  // Moves `state` (a uniform sample) to within `distance` of scratch_ along the straight line.
  void interpolate_toward(ob::State* state, double distance) {
    const double d = space_->distance(scratch_, state);
    if (d > distance && d > 0) space_->interpolate(scratch_, state, distance / d, state);
  }

  ob::State* scratch_ = nullptr;
};

}  // namespace

void seed_sampler(ob::StateSpace& space, std::uint32_t seed) {
  // OMPL rejects a zero seed.
  const std::uint32_t s = seed == 0 ? 1 : seed;
  if (dynamic_cast<ob::RealVectorStateSpace*>(&space) == nullptr &&
      dynamic_cast<ob::SE2StateSpace*>(&space) == nullptr) {
    return;  // other spaces keep OMPL's sampler
  }
  space.setStateSamplerAllocator(
      [s](const ob::StateSpace* sp) { return std::make_shared<SeededSampler>(sp, s); });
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
