#include "idl/dds/error.h"

#include <fmt/format.h>

namespace kvp::dds {

Error make_error(dds_return_t code, std::string_view what) {
  return Error{code, fmt::format("{}: {} ({})", what, dds_strretcode(code), code)};
}

Result<dds_entity_t> check_entity(dds_entity_t handle, std::string_view what) {
  if (handle < 0) return std::unexpected(make_error(handle, what));
  return handle;
}

Result<void> check(dds_return_t ret, std::string_view what) {
  if (ret < 0) return std::unexpected(make_error(ret, what));
  return {};
}

}  // namespace kvp::dds
