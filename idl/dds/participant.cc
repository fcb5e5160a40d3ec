#include "idl/dds/participant.h"

#include <cstdlib>
#include <map>
#include <mutex>

namespace kvp::dds {
namespace {

// Kept in step with deploy/cyclonedds/loopback.xml (a test compares the two).
constexpr const char* kLoopbackXml =
    R"(<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any">)"
    R"(<General><Interfaces><NetworkInterface name="lo"/></Interfaces>)"
    R"(<AllowMulticast>false</AllowMulticast></General>)"
    R"(<Discovery><ParticipantIndex>auto</ParticipantIndex>)"
    R"(<MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>)"
    R"(<Peers><Peer Address="127.0.0.1"/></Peers></Discovery>)"
    R"(</Domain></CycloneDDS>)";

}  // namespace

const std::string& loopback_config() {
  static const std::string text = kLoopbackXml;
  return text;
}

std::string resolve_config(const DomainConfig& config) {
  if (!config.config.empty()) return config.config;
  if (const char* env = std::getenv("KVP_DDS_CONFIG"); env != nullptr && *env != '\0') {
    std::string value = env;
    if (value.find('<') != std::string::npos || value.starts_with("file://")) return value;
    return "file://" + value;
  }
  return loopback_config();
}

// One domain entity per domain id per process: Cyclone refuses a second dds_create_domain for
// the same id, and deleting the domain deletes every participant on it, so it is shared.
struct Participant::DomainRef {
  Entity domain;
};

namespace {
std::mutex g_domains_mutex;
std::map<uint32_t, std::weak_ptr<Participant::DomainRef>>& domains() {
  static std::map<uint32_t, std::weak_ptr<Participant::DomainRef>> map;
  return map;
}
}  // namespace

Result<Participant> Participant::create(const DomainConfig& config) {
  if (config.domain_id > 230) {
    return std::unexpected(
        Error{DDS_RETCODE_BAD_PARAMETER, "domain id must be at most 230 (port numbers)"});
  }
  Participant p;
  p.domain_id_ = config.domain_id;
  {
    std::lock_guard lock(g_domains_mutex);
    auto& slot = domains()[config.domain_id];
    p.domain_ = slot.lock();
    if (!p.domain_) {
      const std::string xml = resolve_config(config);
      dds_entity_t domain = dds_create_domain(config.domain_id, xml.c_str());
      if (domain < 0) {
        return std::unexpected(
            make_error(domain, "dds_create_domain " + std::to_string(config.domain_id)));
      }
      p.domain_ = std::make_shared<DomainRef>();
      p.domain_->domain = Entity(domain);
      slot = p.domain_;
    }
  }
  auto handle = check_entity(dds_create_participant(config.domain_id, nullptr, nullptr),
                             "dds_create_participant");
  if (!handle) return std::unexpected(handle.error());
  p.participant_ = Entity(*handle);
  return p;
}

}  // namespace kvp::dds
