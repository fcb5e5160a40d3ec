#pragma once
// QoS profiles of KVP's topics (idl/README.md tables them). One profile per topic, used for the
// topic, its readers and its writers alike so that requested and offered QoS always match.

#include <memory>

#include <dds/dds.h>

namespace kvp::dds {

/// Owns a dds_qos_t.
struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

enum class Durability { kVolatile, kTransientLocal };

/// The knobs KVP varies between topics; everything else is Cyclone's default.
struct QosProfile {
  bool reliable = true;
  Durability durability = Durability::kVolatile;
  int32_t history_depth = 1;       // KEEP_LAST depth per instance; 0 selects KEEP_ALL
  double liveliness_lease = 0.0;   // seconds of AUTOMATIC liveliness lease; 0: infinite
  double deadline = 0.0;           // seconds between samples per instance; 0: infinite
  double max_blocking_time = 1.0;  // seconds a reliable write may block on full history
  /// EXCLUSIVE ownership: a reader takes an instance's samples only from its strongest live
  /// writer (the active server: server/README.md, "Standby servers"). Readers and writers of
  /// a topic must agree, so it is part of the topic's profile.
  bool exclusive = false;
  int32_t ownership_strength = 0;  // of a writer, with `exclusive`; ignored by readers
};

/// Makes a dds_qos_t from the profile.
Qos make_qos(const QosProfile& profile);

}  // namespace kvp::dds
