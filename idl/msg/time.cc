#include "idl/msg/time.h"

#include <chrono>

namespace kvp::msg {

Time now() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return {static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)};
}

double to_seconds(const Time& t) { return t.sec + t.nanosec * 1e-9; }

}  // namespace kvp::msg
