#pragma once
// What every `kvp` command shares: the common options, the Client they make, and the mapping
// of outcomes and errors to exit codes (client/README.md tables them).

#include <chrono>
#include <memory>
#include <ostream>
#include <string>

#include "client/client.h"
#include "client/error.h"
#include "idl/msg/types.h"

namespace kvp::client::cli {

enum ExitCode : int {
  kExitOk = 0,        // succeeded (or the command did what it was asked)
  kExitUsage = 2,     // bad command line
  kExitFailed = 3,    // the request ended FAILED (no plan, invalid request, step failure)
  kExitCanceled = 4,  // the request ended CANCELED
  kExitAborted = 5,   // the request ended ABORTED
  kExitTimeout = 6,   // no answer in time (no server?)
  kExitError = 7,     // DDS, I/O, tool or other error; the server was lost
  kExitNotFound = 8,  // a server answers, but knows nothing of the request id
};

struct CommonOptions {
  uint32_t domain_id = 0;
  std::string dds_config;  // a file path, file:// URIs or XML text
  double timeout = 10.0;   // seconds to wait for an answer
  std::string client_id;
};

/// The exit code of a terminal request state.
int exit_code(msg::RequestState state);
/// The exit code of an error.
int exit_code(const Error& error);

/// A plain path becomes a file:// URI; XML text and URIs are kept.
std::string dds_config_uri(const std::string& option);

std::chrono::milliseconds to_ms(double seconds);

Result<std::unique_ptr<Client>> make_client(const CommonOptions& options);

/// Waits for a server's status writer (up to `timeout`), then for its transient-local history
/// to have arrived: at least 300 ms after the match and 150 ms without a new request heard of,
/// at most 900 ms after the match. False when no server was matched within `timeout`.
///
/// Why a settling time: Cyclone's dds_reader_wait_for_historical_data returns at once for
/// transient-local readers (it only waits with a durability service), and the history arrives
/// after the match (heartbeat, ack-nack, retransmission: milliseconds on loopback), so the match
/// alone does not say the history is complete.
bool wait_for_history(const Client& client, std::chrono::milliseconds timeout);

enum class Lookup {
  kFound,     // a status or a plan of the request was heard of
  kNotFound,  // a server is there and its history has arrived without the request
  kNoServer,  // no server within the time-out
};

/// Whether a server knows `request_id`: within about 1 s of discovering the server, whatever
/// `timeout` (which bounds only the wait for a server).
Lookup look_up(const Client& client, const std::string& request_id,
               std::chrono::milliseconds timeout);

/// The error of a look_up() that did not find the request.
Error lookup_error(const Client& client, const std::string& request_id, Lookup lookup,
                   double timeout_s);

/// After a follow() found nothing: kNotFound when a server is there, kTimeout otherwise.
Error classify_missing(const Client& client, const std::string& request_id, const Error& error);

/// Prints "kvp: error: ..." and returns exit_code(error).
int report(std::ostream& err, const Error& error);

}  // namespace kvp::client::cli
