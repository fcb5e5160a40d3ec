#pragma once
// The KVP client: requests plans (and their execution) from a KVP server over DDS, cancels
// them, follows requests started by anyone, and lists the requests it has heard of.
//
//   auto client = kvp::client::Client::create({.domain_id = 0}).value();
//   kvp::msg::PlanRequest req;
//   req.domain = "mobile-manipulation";
//   req.goal = "(holding robot1 block1)";
//   req.options.mode = kvp::msg::Mode::kPlanAndExecute;
//   auto handle = client->request(req).value();
//   auto outcome = handle.result().get();  // Result<Outcome>
//
// Protocol (idl/README.md, "Protocol"): the client writes PlanRequest_ and Cancel_ and reads
// Plan_ and ExecutionStatus_, all keyed by request_id and transient-local, so follow() of a
// request started elsewhere receives its latest plan revision and status.
//
// Threads: one background thread owned by the Client waits on a DDS waitset (never in Cyclone's
// listener threads), takes samples, routes them to the requests' handles and runs callbacks.
// Thread safety: every method may be called from any thread, including from callbacks, except
// the destructor (not from a callback).
// Ownership: the Client owns its participant, readers, writers and thread; handles share only
// their request's state and stay valid after the Client is destroyed.

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "client/error.h"
#include "client/request.h"
#include "idl/msg/types.h"

namespace kvp::client {

struct ClientOptions {
  uint32_t domain_id = 0;  // 0..230
  /// Cyclone XML text or file:// URIs; empty: $KVP_DDS_CONFIG or the loopback default.
  std::string dds_config;
  /// Written into every request and cancel; empty: "kvp-<host>-<pid>-<random>".
  std::string client_id;
  /// Defaults for request() and follow().
  Timeouts timeouts;
};

/// What is known about a request from its latest status sample (anyone's request).
struct RequestInfo {
  std::string request_id;
  std::string client_id;
  msg::RequestState state = msg::RequestState::kAccepted;
  uint32_t revision = 0;
  float progress = 0;
  std::string reason;
  msg::Time stamp;
  bool has_plan = false;
  /// Fleet dispatch: the robot executing the request or the one it waits for (empty before
  /// one is chosen), and how many requests are served on it first (0: executing).
  std::string robot_id;
  uint32_t queue_position = 0;
};

class Client {
 public:
  /// Creates the participant, readers, writers and the background thread.
  static Result<std::unique_ptr<Client>> create(ClientOptions options);

  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  /// Stops the thread; pending requests end with ErrorCode::kShutdown.
  ~Client();

  /// Sends a request. Empty request_id: one is generated ("<client_id>/<n>"); empty client_id:
  /// this client's. Errors: kInvalidArgument (the request fails idl validation, or its id is
  /// already followed by this client and not finished), kDds, kShutdown.
  Result<RequestHandle> request(msg::PlanRequest request, Callbacks callbacks = {},
                                std::optional<Timeouts> timeouts = std::nullopt);

  /// Writes a Cancel_ for `request_id` (anyone's request). Returns once written; the handle's
  /// result tells when the server has canceled it. Waits up to `match_timeout` for the server's
  /// reader so that a short-lived process does not lose the cancel with its writer.
  Result<void> cancel(const std::string& request_id, std::string reason = "",
                      std::chrono::milliseconds match_timeout = std::chrono::seconds(2));

  /// Follows a request started by someone else (or by this client): its latest plan and status
  /// arrive from the server's transient-local history. A request nobody reports on within the
  /// answer time-out ends with kTimeout.
  Result<RequestHandle> follow(const std::string& request_id, Callbacks callbacks = {},
                               std::optional<Timeouts> timeouts = std::nullopt);

  /// Requests heard of on the status topic, most recent stamp first.
  std::vector<RequestInfo> requests() const;
  /// The latest plan revision heard of for `request_id`.
  std::optional<msg::Plan> latest_plan(const std::string& request_id) const;

  /// Waits until a status writer (a server) is matched; false on time-out.
  bool wait_for_server(std::chrono::milliseconds timeout) const;

  const std::string& client_id() const { return options_.client_id; }
  uint32_t domain_id() const { return options_.domain_id; }

  /// Stops the background thread early and ends pending requests with kShutdown; later calls
  /// fail with kShutdown. Idempotent. From a callback it only asks the thread to stop.
  void shutdown();

 private:
  struct Impl;
  explicit Client(ClientOptions options);
  void run();

  ClientOptions options_;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
};

}  // namespace kvp::client
