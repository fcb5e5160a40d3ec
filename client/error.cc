#include "client/error.h"

namespace kvp::client {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return "invalid argument";
    case ErrorCode::kDds:
      return "dds";
    case ErrorCode::kTimeout:
      return "timeout";
    case ErrorCode::kServerLost:
      return "server lost";
    case ErrorCode::kNoPlan:
      return "no plan";
    case ErrorCode::kShutdown:
      return "shutdown";
    case ErrorCode::kNotFound:
      return "not found";
    case ErrorCode::kIo:
      return "i/o";
    case ErrorCode::kTool:
      return "tool";
  }
  return "unknown";
}

}  // namespace kvp::client
