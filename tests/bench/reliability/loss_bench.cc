// Completion time and replans of both scenarios against transmit loss (issue 12). Each cell is
// `--runs` end-to-end runs on one deployment whose every process drops `loss` % of the packets
// it sends (Cyclone's Internal/Test/XmitLossiness), with the robust supervision settings of
// tests/reliability/soak.cc. Prints a Markdown table for tests/bench/README.md.
//
//   kvp_loss_bench [--runs N] [--loss P]... [--scenario force_sensing|mobile_manipulation]...

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "soak.h"

using namespace kvp;

int main(int argc, char** argv) {
  int runs = 5;
  uint32_t domain = 170;
  std::vector<int> losses;
  std::vector<std::string> scenarios;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--runs") {
      runs = std::atoi(argv[i + 1]);
    } else if (flag == "--loss") {
      losses.push_back(std::atoi(argv[i + 1]));
    } else if (flag == "--scenario") {
      scenarios.push_back(argv[i + 1]);
    } else if (flag == "--domain") {
      domain = static_cast<uint32_t>(std::atoi(argv[i + 1]));
    } else {
      fmt::print(stderr, "unknown option {}\n", flag);
      return 2;
    }
  }
  if (losses.empty()) losses = {0, 10, 20, 40};
  if (scenarios.empty()) scenarios = {"force_sensing", "mobile_manipulation"};
  fmt::print(
      "| scenario | loss % | runs | succeeded | failed | no end | mean s | max s | replans "
      "| steps twice |\n|---|---|---|---|---|---|---|---|---|---|\n");
  bool all_ended = true;
  for (const auto& name : scenarios) {
    const auto s = name == "force_sensing" ? test::force_sensing_scenario()
                                           : test::mobile_manipulation_scenario();
    for (int loss : losses) {
      const auto r = test::soak(s, test::robust_fleet(s, domain++, loss * 10, 100), runs,
                                std::chrono::seconds(240));
      if (!r.started) {
        fmt::print("| {} | {} | - | the deployment did not start | | | | | | |\n", name, loss);
        all_ended = false;
        continue;
      }
      const int n = static_cast<int>(r.runs.size());
      fmt::print("| {} | {} | {} | {} | {} | {} | {:.1f} | {:.1f} | {} | {} |\n", name, loss, n,
                 r.succeeded(), n - r.succeeded() - r.hung(), r.hung(), r.mean_seconds(),
                 r.max_seconds(), r.replans(), r.repeated.size());
      std::fflush(stdout);
      all_ended = all_ended && r.hung() == 0 && r.repeated.empty() && n == runs;
    }
  }
  return all_ended ? 0 : 1;
}
