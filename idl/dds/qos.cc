#include "idl/dds/qos.h"

namespace kvp::dds {
namespace {
dds_duration_t seconds(double s) { return static_cast<dds_duration_t>(s * 1e9); }
}  // namespace

Qos make_qos(const QosProfile& profile) {
  Qos qos(dds_create_qos());
  if (profile.reliable) {
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, seconds(profile.max_blocking_time));
  } else {
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(qos.get(), profile.durability == Durability::kTransientLocal
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
  if (profile.history_depth > 0) {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.history_depth);
  } else {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  }
  if (profile.durability == Durability::kTransientLocal) {
    // Late joiners get the writer's history: the same depth per instance as the history.
    dds_qset_durability_service(
        qos.get(), 0, profile.history_depth > 0 ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL,
        profile.history_depth > 0 ? profile.history_depth : 1, DDS_LENGTH_UNLIMITED,
        DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  // Always set, infinite when 0: an entity inherits what its QoS leaves unset from its topic,
  // and a reader that requests no lease must not inherit the topic's.
  dds_qset_liveliness(
      qos.get(), DDS_LIVELINESS_AUTOMATIC,
      profile.liveliness_lease > 0 ? seconds(profile.liveliness_lease) : DDS_INFINITY);
  dds_qset_deadline(qos.get(), profile.deadline > 0 ? seconds(profile.deadline) : DDS_INFINITY);
  if (profile.exclusive) {
    dds_qset_ownership(qos.get(), DDS_OWNERSHIP_EXCLUSIVE);
    dds_qset_ownership_strength(qos.get(), profile.ownership_strength);
  }
  return qos;
}

}  // namespace kvp::dds
