#include "idl/dds/origin.h"

#include <cstring>

#include <fmt/format.h>

namespace kvp::dds {
namespace {

std::string to_hex(const uint8_t* data, size_t n) {
  std::string out;
  out.reserve(2 * n);
  for (size_t i = 0; i < n; ++i) out += fmt::format("{:02x}", data[i]);
  return out;
}

}  // namespace

std::string ParticipantGuid::identity_prefix() const { return to_hex(bytes.data(), 6); }
std::string ParticipantGuid::hex() const { return to_hex(bytes.data(), bytes.size()); }

std::optional<ParticipantGuid> writer_participant(dds_entity_t reader,
                                                  dds_instance_handle_t publication) {
  if (publication == 0) return std::nullopt;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return std::nullopt;
  ParticipantGuid guid;
  static_assert(sizeof(ep->participant_key.v) == 16);
  std::memcpy(guid.bytes.data(), ep->participant_key.v, guid.bytes.size());
  dds_builtintopic_free_endpoint(ep);
  return guid;
}

}  // namespace kvp::dds
