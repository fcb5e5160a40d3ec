#pragma once
// Test helpers for the strict-input tests: every key and every scalar of a YAML text with its
// byte offset, and seeded typos of a key.

#include <yaml-cpp/yaml.h>

#include <random>
#include <string>
#include <vector>

namespace kvp::test {

struct Spot {
  std::string path;  ///< "domains[1].world_facts.within", for messages
  std::string text;  ///< the key or the scalar as written (quotes included)
  std::size_t offset = 0;
  int line = 0, column = 0;  ///< 1-based
};

struct Spots {
  std::vector<Spot> keys;     ///< keys of the maps whose keys the format fixes
  std::vector<Spot> scalars;  ///< every scalar value
};

/// Walks `yaml`; the keys of maps at paths in `free_maps` ("domains[].roles", "actions":
/// names chosen by the user, not by the format) are not collected, their values are walked.
Spots walk(const std::string& yaml, const std::vector<std::string>& free_maps);

/// `key` with one seeded edit (dropped, doubled, swapped or replaced letter), never `key` itself
/// nor one of `avoid`.
std::string typo(const std::string& key, std::mt19937& rng, const std::vector<std::string>& avoid);

/// `text` with `spot` replaced by `replacement`.
std::string replaced(const std::string& text, const Spot& spot, const std::string& replacement);

}  // namespace kvp::test
