#pragma once
// Conversions between the C++ message types (idl/msg/types.h) and the C types idlc generates.
// to_c allocates the C sample's strings and sequences with Cyclone's allocator: release them
// with dds_sample_free(&c, descriptor, DDS_FREE_CONTENTS) (Writer does). from_c copies.

#include "idl/msg/types.h"
#include "kvp_msgs/AgentStatus.h"
#include "kvp_msgs/Cancel.h"
#include "kvp_msgs/ExecutionStatus.h"
#include "kvp_msgs/Plan.h"
#include "kvp_msgs/PlanRequest.h"
#include "kvp_msgs/Server.h"
#include "kvp_msgs/Step.h"
#include "kvp_msgs/WorldState.h"

namespace kvp::msg {

#define KVP_MSG_CONVERSIONS(Type)                              \
  void to_c(const Type& in, kvp_msgs_msg_dds__##Type##_& out); \
  Type from_c(const kvp_msgs_msg_dds__##Type##_& in);

KVP_MSG_CONVERSIONS(WorldState)
KVP_MSG_CONVERSIONS(PlanRequest)
KVP_MSG_CONVERSIONS(Plan)
KVP_MSG_CONVERSIONS(StepCommand)
KVP_MSG_CONVERSIONS(StepResult)
KVP_MSG_CONVERSIONS(ExecutionStatus)
KVP_MSG_CONVERSIONS(AgentStatus)
KVP_MSG_CONVERSIONS(Cancel)
KVP_MSG_CONVERSIONS(ServerPresence)

#undef KVP_MSG_CONVERSIONS

}  // namespace kvp::msg
