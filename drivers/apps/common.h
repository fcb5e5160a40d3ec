#pragma once
// Command-line pieces shared by kvp-agent and kvp-sim.

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "idl/dds/participant.h"

namespace kvp::drivers::apps {

struct CommonOptions {
  uint32_t domain_id = 0;
  std::string dds_config;  // a file path, a file:// URI or XML text; empty: KVP's loopback
  std::string scenario;
  double speed = 1.0;
  std::string log_level = "info";
};

/// Adds --domain-id, --dds-config, --scenario, --speed, --log-level.
void add_common_options(CLI::App& app, CommonOptions& options);

/// Logs to stderr (stdout carries only the "ready" line tests and scripts wait for).
void setup_logging(const std::string& name, const std::string& level);

/// The DomainConfig of the options (a plain path becomes a file:// URI).
dds::DomainConfig domain_config(const CommonOptions& options);

}  // namespace kvp::drivers::apps
