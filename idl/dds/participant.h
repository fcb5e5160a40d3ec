#pragma once
// A DDS domain participant on a domain configured by the project: by default KVP's loopback
// configuration (deploy/cyclonedds/loopback.xml, embedded in the library so binaries work from
// anywhere), never the network at large. CYCLONEDDS_URI is ignored on purpose: a stray
// environment variable must not put the server on a real network.
//
//   auto participant = kvp::dds::Participant::create({.domain_id = 42});
//   if (!participant) spdlog::error("{}", participant.error().message);

#include <cstdint>
#include <memory>
#include <string>

#include "idl/dds/entity.h"
#include "idl/dds/error.h"

namespace kvp::dds {

/// Where a participant lives. `config` is Cyclone XML text or a comma-separated list of
/// file:// URIs; empty selects $KVP_DDS_CONFIG if set (a file path or XML), else the embedded
/// loopback configuration.
struct DomainConfig {
  uint32_t domain_id = 0;
  std::string config;
};

/// The loopback configuration text compiled into the library.
const std::string& loopback_config();

/// Resolves an empty DomainConfig::config as described above.
std::string resolve_config(const DomainConfig& config);

/// Owns a participant (and, while it lives, a reference to the process's domain entity, shared
/// with other participants on the same domain id). Deleting it deletes every reader, writer and
/// topic created from it. Thread safety: all methods may be called from any thread.
class Participant {
 public:
  static Result<Participant> create(const DomainConfig& config);

  dds_entity_t handle() const { return participant_.get(); }
  uint32_t domain_id() const { return domain_id_; }

  struct DomainRef;  // implementation detail: the shared domain entity

 private:
  Participant() = default;

  std::shared_ptr<DomainRef> domain_;
  Entity participant_;  // destroyed before domain_ (members destroy in reverse order)
  uint32_t domain_id_ = 0;
};

}  // namespace kvp::dds
