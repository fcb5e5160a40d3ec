#pragma once
// Errors of the client library. Expected outcomes of a request (FAILED, CANCELED, ABORTED) are
// not errors: they are the RequestState of an Outcome. Errors are what kept the client from
// learning an outcome at all: no answer in time, the server vanished, DDS refused, bad input.

#include <expected>
#include <string>
#include <string_view>

namespace kvp::client {

enum class ErrorCode {
  kInvalidArgument,  // the caller's input was refused before anything was sent
  kDds,              // a DDS operation failed
  kTimeout,          // no answer (or no terminal state) within the time-out
  kServerLost,       // the server's writers disappeared before the request ended
  kNoPlan,           // the request ended without a plan sample
  kShutdown,         // the Client was shut down while the request was pending
  kNotFound,         // nothing is known about the request id
  kIo,               // reading or writing a file failed
  kTool,             // an external tool (Graphviz dot) is missing or failed
};

/// A short lower-case name of the code, e.g. "timeout".
std::string_view to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kInvalidArgument;
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;

inline std::unexpected<Error> fail(ErrorCode code, std::string message) {
  return std::unexpected(Error{code, std::move(message)});
}

}  // namespace kvp::client
