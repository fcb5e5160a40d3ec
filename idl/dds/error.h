#pragma once
// Errors of the DDS layer: every Cyclone return code becomes a kvp::dds::Error value; nothing in
// this layer aborts or calls DDS_FATAL.

#include <expected>
#include <string>
#include <string_view>

#include <dds/dds.h>

namespace kvp::dds {

/// A failed DDS operation: the Cyclone return code (< 0) and what was being done.
struct Error {
  dds_return_t code = DDS_RETCODE_ERROR;
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;

/// Turns a negative Cyclone return code into an Error naming the operation.
Error make_error(dds_return_t code, std::string_view what);

/// Returns the entity on success, an Error when `handle` is a negative return code.
Result<dds_entity_t> check_entity(dds_entity_t handle, std::string_view what);

/// Returns success for ret >= 0, an Error otherwise.
Result<void> check(dds_return_t ret, std::string_view what);

}  // namespace kvp::dds
