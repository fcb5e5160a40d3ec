#include "client/cli/common.h"

#include <fmt/format.h>

#include <thread>

namespace kvp::client::cli {

int exit_code(msg::RequestState state) {
  switch (state) {
    case msg::RequestState::kSucceeded:
      return kExitOk;
    case msg::RequestState::kFailed:
      return kExitFailed;
    case msg::RequestState::kCanceled:
      return kExitCanceled;
    case msg::RequestState::kAborted:
      return kExitAborted;
    default:
      return kExitError;  // not terminal: the caller should not ask
  }
}

int exit_code(const Error& error) {
  switch (error.code) {
    case ErrorCode::kInvalidArgument:
      return kExitUsage;
    case ErrorCode::kTimeout:
      return kExitTimeout;
    case ErrorCode::kNotFound:
      return kExitNotFound;
    case ErrorCode::kNoPlan:
      return kExitFailed;
    default:
      return kExitError;
  }
}

std::string dds_config_uri(const std::string& option) {
  if (option.empty() || option.starts_with("<") || option.find("://") != std::string::npos) {
    return option;
  }
  return "file://" + option;
}

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000.0));
}

Result<std::unique_ptr<Client>> make_client(const CommonOptions& options) {
  ClientOptions co;
  co.domain_id = options.domain_id;
  co.dds_config = dds_config_uri(options.dds_config);
  co.client_id = options.client_id;
  co.timeouts.answer = to_ms(options.timeout);
  return Client::create(std::move(co));
}

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// The settling rule of wait_for_history (figures measured: tests/bench/README.md, "kvp").
constexpr auto kHistoryAtLeast = 300ms;  // after the match
constexpr auto kHistoryQuiet = 150ms;    // without a new request heard of
constexpr auto kHistoryAtMost = 900ms;   // after the match, even if samples keep arriving
constexpr auto kPoll = 10ms;

bool known(const Client& client, const std::string& request_id) {
  for (const auto& r : client.requests()) {
    if (r.request_id == request_id) return true;
  }
  return client.latest_plan(request_id).has_value();
}

// Waits out the settling rule from `matched`; `done` ends it early (true: found).
template <typename Done>
bool settle(const Client& client, Clock::time_point matched, Done done) {
  std::size_t count = client.requests().size();
  auto changed = matched;
  for (;;) {
    if (done()) return true;
    const auto now = Clock::now();
    if (now - matched >= kHistoryAtMost) return false;
    if (now - matched >= kHistoryAtLeast && now - changed >= kHistoryQuiet) return false;
    std::this_thread::sleep_for(kPoll);
    if (const std::size_t n = client.requests().size(); n != count) {
      count = n;
      changed = Clock::now();
    }
  }
}

}  // namespace

bool wait_for_history(const Client& client, std::chrono::milliseconds timeout) {
  if (!client.wait_for_server(timeout)) return false;
  settle(client, Clock::now(), [] { return false; });
  return true;
}

Lookup look_up(const Client& client, const std::string& request_id,
               std::chrono::milliseconds timeout) {
  if (known(client, request_id)) return Lookup::kFound;
  if (!client.wait_for_server(timeout)) {
    return known(client, request_id) ? Lookup::kFound : Lookup::kNoServer;
  }
  return settle(client, Clock::now(), [&] { return known(client, request_id); })
             ? Lookup::kFound
             : Lookup::kNotFound;
}

Error lookup_error(const Client& client, const std::string& request_id, Lookup lookup,
                   double timeout_s) {
  if (lookup == Lookup::kNoServer) {
    return Error{ErrorCode::kTimeout, fmt::format("no server on domain {} within {:.1f} s",
                                                  client.domain_id(), timeout_s)};
  }
  return Error{ErrorCode::kNotFound,
               fmt::format("the server on domain {} knows no request {} ('kvp status' lists "
                           "the {} it reports)",
                           client.domain_id(), request_id, client.requests().size())};
}

Error classify_missing(const Client& client, const std::string& request_id, const Error& error) {
  if (error.code != ErrorCode::kTimeout) return error;
  if (client.wait_for_server(std::chrono::milliseconds(0))) {
    return Error{ErrorCode::kNotFound,
                 fmt::format("the server on domain {} reports nothing about request {}",
                             client.domain_id(), request_id)};
  }
  return Error{ErrorCode::kTimeout,
               fmt::format("no server answered on domain {} about request {}: {}",
                           client.domain_id(), request_id, error.message)};
}

int report(std::ostream& err, const Error& error) {
  err << "kvp: error: " << error.message << "\n";
  return exit_code(error);
}

}  // namespace kvp::client::cli
