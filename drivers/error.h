#pragma once
// Errors of the drivers layer: a failed operation (DDS, scenario file, bad option) as a value.

#include <expected>
#include <string>

namespace kvp::drivers {

/// What failed, readable by a user (e.g. "scenario x.yaml: objects[2].pose: expected 7 numbers").
struct Error {
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;

}  // namespace kvp::drivers
