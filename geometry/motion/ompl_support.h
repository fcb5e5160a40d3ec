// Internal to kvp_motion: shared OMPL glue of the arm and base planners (not installed API).
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerStatus.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSpace.h>

#include <ompl/geometric/PathGeometric.h>
#include <cstdint>

#include "geometry/motion/planning_types.h"

namespace kvp::geometry::detail {

ompl::base::PlannerPtr make_planner(const ompl::base::SpaceInformationPtr& si,
                                    const PlanOptions& options);

/// Timer or cancel flag, whichever comes first.
ompl::base::PlannerTerminationCondition make_termination(double seconds,
                                                         const std::atomic<bool>* cancel);

/// Greedy shortcutting: keeps the start, then repeatedly the farthest later waypoint joined to
/// the last kept one by a valid straight motion (stops shortening at ptc). The result stays a
/// few straight segments, which the rest-to-rest time parameterisation needs; OMPL's
/// simplify() adds B-spline smoothing that multiplies the waypoints.
void shortcut(const ompl::base::SpaceInformationPtr& si, ompl::geometric::PathGeometric& path,
              const ompl::base::PlannerTerminationCondition& ptc);

/// Gives `space` a uniform sampler seeded with `seed` (instead of OMPL's process-wide seed
/// sequence), so a planner using only the space's sampler is deterministic.
void seed_sampler(ompl::base::StateSpace& space, std::uint32_t seed);

PlanStatus to_status(ompl::base::PlannerStatus status, bool exact, const std::atomic<bool>* cancel);

}  // namespace kvp::geometry::detail
