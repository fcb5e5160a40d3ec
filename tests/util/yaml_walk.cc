#include "yaml_walk.h"

#include <algorithm>

namespace kvp::test {
namespace {

// The source text of a scalar at `offset`: a quoted scalar with its quotes, else `scalar`.
std::string as_written(const std::string& yaml, std::size_t offset, const std::string& scalar) {
  if (offset < yaml.size() && (yaml[offset] == '"' || yaml[offset] == '\'')) {
    const std::size_t end = yaml.find(yaml[offset], offset + 1);
    return yaml.substr(offset, end - offset + 1);
  }
  return scalar;
}

Spot spot(const std::string& yaml, const YAML::Node& n, std::string path) {
  const YAML::Mark m = n.Mark();
  return {std::move(path), as_written(yaml, static_cast<std::size_t>(m.pos), n.Scalar()),
          static_cast<std::size_t>(m.pos), m.line + 1, m.column + 1};
}

void visit(const std::string& yaml, const YAML::Node& n, const std::string& path,
           const std::string& pattern, const std::vector<std::string>& free_maps, Spots& out) {
  if (n.IsScalar()) {
    out.scalars.push_back(spot(yaml, n, path));
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      visit(yaml, n[i], path + "[" + std::to_string(i) + "]", pattern + "[]", free_maps, out);
    }
  } else if (n.IsMap()) {
    const bool free = std::find(free_maps.begin(), free_maps.end(), pattern) != free_maps.end();
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const std::string sub = path.empty() ? key : path + "." + key;
      if (!free) out.keys.push_back(spot(yaml, kv.first, sub));
      const std::string sub_pattern =
          free ? pattern + ".*" : (pattern.empty() ? key : pattern + "." + key);
      visit(yaml, kv.second, sub, sub_pattern, free_maps, out);
    }
  }
}

}  // namespace

Spots walk(const std::string& yaml, const std::vector<std::string>& free_maps) {
  Spots out;
  visit(yaml, YAML::Load(yaml), "", "", free_maps, out);
  return out;
}

std::string typo(const std::string& key, std::mt19937& rng, const std::vector<std::string>& avoid) {
  const std::string letters = "abcdefghijklmnopqrstuvwxyz_";
  for (;;) {
    std::string t = key;
    std::uniform_int_distribution<std::size_t> at(0, t.size() - 1);
    const std::size_t i = at(rng);
    switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
      case 0:
        if (t.size() > 1) t.erase(i, 1);
        break;
      case 1:
        t.insert(i, 1, t[i]);
        break;
      case 2:
        if (i + 1 < t.size()) std::swap(t[i], t[i + 1]);
        break;
      default:
        t[i] = letters[std::uniform_int_distribution<std::size_t>(0, letters.size() - 1)(rng)];
        break;
    }
    if (t != key && std::find(avoid.begin(), avoid.end(), t) == avoid.end()) return t;
  }
}

std::string replaced(const std::string& text, const Spot& spot, const std::string& replacement) {
  std::string out = text;
  out.replace(spot.offset, spot.text.size(), replacement);
  return out;
}

}  // namespace kvp::test
