#pragma once
#include "idl/msg/types.h"

namespace kvp::msg {
/// The current wall-clock time (system_clock) as a message Time.
Time now();
/// Seconds since the epoch as a double.
double to_seconds(const Time& t);
}  // namespace kvp::msg
