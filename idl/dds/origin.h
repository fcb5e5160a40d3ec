#pragma once
// Who wrote a sample: the participant of the matched writer named by a taken sample's
// SampleInfo::publication_handle, from Cyclone's discovery data (dds_get_matched_publication_data).
//
// Under DDS Security (PKI-DH) the first 6 bytes of a participant's GUID prefix are derived from
// its authenticated certificate's subject name (the flag bit 0x80, then the first 47 bits of
// SHA-256 over the DER-encoded subject; the authentication plugin refuses a peer whose GUID does
// not match its certificate), so they identify the identity, not just the process.
// deploy/security/make-deployment.sh writes that prefix for each identity into subjects.txt.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <dds/dds.h>

namespace kvp::dds {

/// A participant's GUID (16 bytes: 12 of prefix, 4 of entity id).
struct ParticipantGuid {
  std::array<uint8_t, 16> bytes{};
  bool operator==(const ParticipantGuid&) const = default;
  auto operator<=>(const ParticipantGuid&) const = default;

  /// The 6 bytes that name the authenticated identity under DDS Security, as 12 hex digits.
  std::string identity_prefix() const;
  /// All 16 bytes as 32 hex digits.
  std::string hex() const;
};

/// The participant of the writer `publication` matched by `reader`; nullopt when the writer is
/// no longer known (it left between the write and the take) or `publication` is 0.
/// Thread safety: as Cyclone (any thread).
std::optional<ParticipantGuid> writer_participant(dds_entity_t reader,
                                                  dds_instance_handle_t publication);

}  // namespace kvp::dds
