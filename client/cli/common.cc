#include "client/cli/common.h"

#include <fmt/format.h>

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
