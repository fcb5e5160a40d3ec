// Coverage feedback for libFuzzer when the fuzz target is built with GCC
// (-fsanitize-coverage=trace-pc). libFuzzer 14 rejects trace-pc, so this definition replaces
// its stub (linked first, with --allow-multiple-definition): every instrumented edge bumps a
// counter in libFuzzer's "extra counters" section, which libFuzzer uses as coverage features.
// Needed because clang 14 cannot compile libstdc++ 12's <expected> (knowledge/README.md).
#include <cstdint>

extern "C" {
__attribute__((section("__libfuzzer_extra_counters"))) uint8_t kvp_fuzz_counters[1 << 16];

__attribute__((no_sanitize_address, no_sanitize_undefined, no_sanitize_coverage)) void
__sanitizer_cov_trace_pc() {
  auto pc = reinterpret_cast<uintptr_t>(__builtin_return_address(0));
  uintptr_t h = (pc ^ (pc >> 16)) * 0x9e3779b1u;
  uint8_t& c = kvp_fuzz_counters[(h >> 8) & ((1 << 16) - 1)];
  if (c != 255) ++c;
}
}
