#pragma once
// The topic of each message type: DDS topic name (ROS 2 style "rt/..."), generated C type and
// descriptor, and QoS profile. idl/README.md tables the same facts.

#include "idl/dds/qos.h"
#include "idl/msg/convert.h"
#include "idl/msg/types.h"

namespace kvp::msg {

template <class M>
struct Topic;

/// Heartbeat period agents publish AgentStatus at, and the liveliness lease readers supervise.
inline constexpr double kHeartbeatPeriod = 0.2;  // seconds
inline constexpr double kAgentLease = 1.0;       // seconds: 5 missed heartbeats
/// The liveliness lease a server's presence offers by default (server.yaml standby.lease), and
/// the period it re-announces itself at.
inline constexpr double kServerLease = 1.0;           // seconds
inline constexpr double kServerPresencePeriod = 0.2;  // seconds

#define KVP_TOPIC(Type, topic_name, ...)                                                           \
  template <>                                                                                      \
  struct Topic<Type> {                                                                             \
    using C = kvp_msgs_msg_dds__##Type##_;                                                         \
    static constexpr const char* kName = topic_name;                                               \
    static const dds_topic_descriptor_t& descriptor() { return kvp_msgs_msg_dds__##Type##__desc; } \
    static dds::QosProfile qos() { return dds::QosProfile{__VA_ARGS__}; }                          \
  };

using dds::Durability;
// clang-format off
//        type             topic name                 reliable durability                 depth lease         deadline blocking exclusive
KVP_TOPIC(WorldState,      "rt/kvp/world_state",      true, Durability::kTransientLocal, 1,    0.0,          0.0, 1.0, false)
KVP_TOPIC(PlanRequest,     "rt/kvp/plan_request",     true, Durability::kTransientLocal, 1,    0.0,          0.0, 1.0, false)
KVP_TOPIC(Plan,            "rt/kvp/plan",             true, Durability::kTransientLocal, 1,    0.0,          0.0, 1.0, true)
KVP_TOPIC(StepCommand,     "rt/kvp/step_command",     true, Durability::kVolatile,       16,   0.0,          0.0, 1.0, true)
KVP_TOPIC(StepResult,      "rt/kvp/step_result",      true, Durability::kVolatile,       0,    0.0,          0.0, 1.0, false)
KVP_TOPIC(ExecutionStatus, "rt/kvp/execution_status", true, Durability::kTransientLocal, 1,    0.0,          0.0, 1.0, true)
KVP_TOPIC(AgentStatus,     "rt/kvp/agent_status",     true, Durability::kVolatile,       1,    kAgentLease,  0.0, 1.0, false)
KVP_TOPIC(Cancel,          "rt/kvp/cancel",           true, Durability::kTransientLocal, 1,    0.0,          0.0, 1.0, false)
KVP_TOPIC(ServerPresence,  "rt/kvp/server_presence",  true, Durability::kVolatile,       1,    kServerLease, 0.0, 1.0, false)
// clang-format on
#undef KVP_TOPIC

}  // namespace kvp::msg
