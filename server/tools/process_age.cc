#include "server/tools/process_age.h"

#include <time.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace kvp::server::tools {

double process_age_s() {
  std::ifstream in("/proc/self/stat");
  const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Field 2 (the command name, in parentheses) may hold spaces: count fields after its ')'.
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(stat.substr(close + 1));
  std::string field;
  // After ')': field 3 (state) is the first; starttime is field 22, the 20th.
  for (int i = 0; i < 20 && fields >> field; ++i) {
  }
  if (!fields) return 0;
  const long ticks = sysconf(_SC_CLK_TCK);
  timespec now{};
  if (ticks <= 0 || clock_gettime(CLOCK_BOOTTIME, &now) != 0) return 0;
  const double started = std::stod(field) / static_cast<double>(ticks);
  const double age = static_cast<double>(now.tv_sec) + now.tv_nsec * 1e-9 - started;
  return age > 0 ? age : 0;
}

}  // namespace kvp::server::tools
