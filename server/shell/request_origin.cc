#include "server/shell/request_origin.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "server/engine/engine.h"

namespace kvp::server {

std::optional<RequestOrigins> RequestOrigins::from_environment() {
  const char* path = std::getenv("KVP_SECURITY_IDENTITIES");
  if (path == nullptr || *path == '\0') return RequestOrigins(Subjects{});
  std::ifstream in(path);
  Subjects subjects;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string prefix, name, role, subject;
    if (!(fields >> prefix >> name >> role)) continue;
    std::getline(fields >> std::ws, subject);
    if (prefix.size() != 12 || subject.empty()) continue;
    subjects[prefix] = subject;
  }
  if (subjects.empty()) {
    spdlog::error("KVP_SECURITY_IDENTITIES={}: no identities read", path);
    return std::nullopt;
  }
  spdlog::info("secured: {} identities from {}; cancels bound to the requester's identity",
               subjects.size(), path);
  return RequestOrigins(std::move(subjects));
}

std::string RequestOrigins::describe(const std::optional<dds::ParticipantGuid>& writer) const {
  if (!writer) return "an unknown writer";
  if (auto it = subjects_.find(writer->identity_prefix()); it != subjects_.end()) {
    return fmt::format("\"{}\" (participant {})", it->second, writer->hex());
  }
  return fmt::format("participant {}", writer->hex());
}

void RequestOrigins::on_request(const msg::PlanRequest& request, dds_entity_t reader,
                                dds_instance_handle_t publication) {
  const auto writer = dds::writer_participant(reader, publication);
  spdlog::info("request {} (client id {}) from {}", request.request_id, request.client_id,
               describe(writer));
  // Requests are named by (client_id, request_id) (idl/README.md, "Identity").
  const std::string key = to_string(RequestKey{request.client_id, request.request_id});
  if (!writer || writers_.contains(key)) return;
  writers_.emplace(key, *writer);
  order_.push_back(key);
  // Bounded: the oldest requests have long ended; a cancel of one is refused (secured).
  while (order_.size() > capacity_) {
    writers_.erase(order_.front());
    order_.pop_front();
  }
}

bool RequestOrigins::allow_cancel(const msg::Cancel& cancel, dds_entity_t reader,
                                  dds_instance_handle_t publication) {
  if (!secured()) return true;
  const auto writer = dds::writer_participant(reader, publication);
  const auto it = writers_.find(to_string(RequestKey{cancel.client_id, cancel.request_id}));
  if (it == writers_.end()) {
    spdlog::warn("cancel of request {} from {} refused: the request's origin is unknown",
                 cancel.request_id, describe(writer));
    return false;
  }
  if (!writer || writer->identity_prefix() != it->second.identity_prefix()) {
    spdlog::warn("cancel of request {} from {} refused: the request came from {}",
                 cancel.request_id, describe(writer), describe(it->second));
    return false;
  }
  return true;
}

}  // namespace kvp::server
