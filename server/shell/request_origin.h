#pragma once
// Application rules on top of DDS Security (deploy/security/README.md, "Application rules"):
// each request is bound to the participant that wrote it, a cancel is honoured only from the
// same identity, and the request's authenticated subject name is logged.
//
// Secured (the identities file of deploy/security/make-deployment.sh is loaded): a writer's
// identity is the 6-byte GUID prefix the authentication plugin derives from its certificate's
// subject (idl/dds/origin.h), so a cancel from any process of the same identity is honoured and
// one from any other identity, or from a writer whose origin is unknown, is refused and logged.
// Plain (no identities file): nothing on the wire is authenticated, so cancels are honoured as
// before and the writer's participant GUID is logged for the record only.
//
// Thread safety: none; the server's I/O thread owns it.

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "idl/dds/origin.h"
#include "idl/msg/types.h"

namespace kvp::server {

class RequestOrigins {
 public:
  /// identity prefix (12 hex digits) -> subject name; empty: plain deployment.
  using Subjects = std::map<std::string, std::string>;

  /// Reads the identities file named by $KVP_SECURITY_IDENTITIES (lines "<prefix> <name> <role>
  /// <subject...>"), if set. nullopt when the variable is set but the file is unreadable or empty,
  /// so that a server meant to be secured does not start with the rules off.
  static std::optional<RequestOrigins> from_environment();

  explicit RequestOrigins(Subjects subjects, size_t capacity = 4096)
      : subjects_(std::move(subjects)), capacity_(capacity) {}

  bool secured() const { return !subjects_.empty(); }

  /// Records who wrote `request` (the first writer of a request id keeps it) and logs the
  /// subject. `reader` is the request reader, `publication` the sample's publication handle.
  void on_request(const msg::PlanRequest& request, dds_entity_t reader,
                  dds_instance_handle_t publication);

  /// Whether `cancel`, taken from `reader` with `publication`, may be honoured (see above);
  /// a refusal is logged with both subjects.
  bool allow_cancel(const msg::Cancel& cancel, dds_entity_t reader,
                    dds_instance_handle_t publication);

  /// The subject name for a writer's participant ("unknown participant <guid>" if none).
  std::string describe(const std::optional<dds::ParticipantGuid>& writer) const;

 private:
  Subjects subjects_;
  size_t capacity_;
  std::map<std::string, dds::ParticipantGuid>
      writers_;                    // (client, request) -> writer's participant
  std::deque<std::string> order_;  // request ids, oldest first
};

}  // namespace kvp::server
