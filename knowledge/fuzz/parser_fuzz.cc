// libFuzzer target for the language front end: the input is a domain, optionally followed by
// "\n%%\n" and a problem; both are parsed and, when they parse, compiled. Any input must give a
// result or one Error, never a crash. Built only with -DKVP_FUZZ=ON and clang.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "knowledge/compile.h"
#include "knowledge/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view in(reinterpret_cast<const char*>(data), size);
  size_t cut = in.find("\n%%\n");
  std::string_view dom = in.substr(0, cut);
  auto d = kvp::knowledge::parse_domain(dom, "fuzz-domain");
  if (cut == std::string_view::npos) {
    if (d) (void)kvp::knowledge::check_domain(*d);
    return 0;
  }
  auto p = kvp::knowledge::parse_problem(in.substr(cut + 4), "fuzz-problem");
  if (d && p) {
    auto c = kvp::knowledge::compile(*d, *p);
    (void)c;
  }
  return 0;
}
