#pragma once
// kvp-web's DDS side: a monitor-only participant. It creates readers only (execution status,
// plans, agent heartbeats, server presence: idl/README.md, "Topics") and never a writer, so it
// can neither request, cancel nor command anything; kvp-web's --allow-cancel adds a separate
// client::Client for cancels. Samples go into a FleetModel; each new plan revision is handed to
// `on_plan` (kvp-web pre-renders its SVG).
//
// Following the active server: plans and statuses are exclusive-ownership topics, so DDS hands
// this reader the samples of the strongest live writer, i.e. the active server; after a takeover
// the new active server's samples (its epoch is a higher strength) replace the old ones, and its
// transient-local history fills in what the monitor missed. Server presence says which server
// that is.
//
// Threads: one background thread waits on a waitset (never Cyclone's listener threads).
// Ownership: owns the participant and its readers; the model must outlive the monitor.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "client/error.h"
#include "client/web/fleet_model.h"

namespace kvp::client::web {

struct MonitorOptions {
  uint32_t domain_id = 0;
  std::string dds_config;  // empty: $KVP_DDS_CONFIG or the loopback default
};

class DdsMonitor {
 public:
  using PlanCallback = std::function<void(const std::string& request_id, uint32_t revision)>;

  static Result<std::unique_ptr<DdsMonitor>> create(MonitorOptions options, FleetModel& model,
                                                    PlanCallback on_plan = {});
  DdsMonitor(const DdsMonitor&) = delete;
  DdsMonitor& operator=(const DdsMonitor&) = delete;
  ~DdsMonitor();

  /// Samples dropped by validation so far, over all readers.
  uint64_t rejected() const;

 private:
  struct Impl;
  DdsMonitor() = default;
  void run();

  std::unique_ptr<Impl> impl_;
  std::thread thread_;
};

}  // namespace kvp::client::web
