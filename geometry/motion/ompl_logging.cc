#include "geometry/motion/ompl_logging.h"

#include <ompl/util/Console.h>
#include <spdlog/spdlog.h>

namespace kvp::geometry {
namespace {

class SpdlogHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    switch (level) {
      case ompl::msg::LOG_DEV2:
      case ompl::msg::LOG_DEV1:
      case ompl::msg::LOG_DEBUG:
      case ompl::msg::LOG_INFO:
        // OMPL informs on every solve; that is detail for a planning server, not news.
        spdlog::debug("ompl: {}", text);
        return;
      case ompl::msg::LOG_WARN:
        spdlog::warn("ompl: {}", text);
        return;
      case ompl::msg::LOG_ERROR:
        spdlog::error("ompl: {}", text);
        return;
      case ompl::msg::LOG_NONE:
        return;
    }
  }
};

}  // namespace

void route_ompl_messages() {
  // Never destroyed: OMPL keeps the raw pointer until the process ends.
  static SpdlogHandler* const handler = [] {
    auto* h = new SpdlogHandler;
    ompl::msg::useOutputHandler(h);
    return h;
  }();
  (void)handler;
  ompl::msg::setLogLevel(spdlog::should_log(spdlog::level::debug) ? ompl::msg::LOG_DEBUG
                                                                  : ompl::msg::LOG_WARN);
}

}  // namespace kvp::geometry
