// Internal to kvp_motion: shared OMPL glue of the arm and base planners (not installed API).
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerStatus.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include "geometry/motion/planning_types.h"

namespace kvp::geometry::detail {

ompl::base::PlannerPtr make_planner(const ompl::base::SpaceInformationPtr& si,
                                    const PlanOptions& options);

/// Timer or cancel flag, whichever comes first.
ompl::base::PlannerTerminationCondition make_termination(double seconds,
                                                         const std::atomic<bool>* cancel);

PlanStatus to_status(ompl::base::PlannerStatus status, bool exact, const std::atomic<bool>* cancel);

}  // namespace kvp::geometry::detail
