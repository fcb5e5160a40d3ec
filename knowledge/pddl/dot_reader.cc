#include "knowledge/pddl/dot_reader.h"

#include <fmt/core.h>

#include <cctype>
#include <map>
#include <unordered_map>
#include <vector>

namespace kvp::pddl {
namespace {

struct DotToken {
  enum class Kind { kId, kString, kPunct, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;
  Location where;
};

std::expected<std::vector<DotToken>, Error> dot_tokens(std::string_view s,
                                                       const std::string& file) {
  std::vector<DotToken> out;
  int line = 1, column = 1;
  std::size_t i = 0;
  auto step = [&]() {
    if (s[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    ++i;
  };
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      step();
      continue;
    }
    if (c == '#' || (c == '/' && i + 1 < s.size() && s[i + 1] == '/')) {
      while (i < s.size() && s[i] != '\n') step();
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      while (i < s.size() && !(s[i] == '*' && i + 1 < s.size() && s[i + 1] == '/')) step();
      if (i < s.size()) {
        step();
        step();
      }
      continue;
    }
    const Location here{line, column};
    if (c == '"') {
      std::string text;
      step();
      while (i < s.size() && s[i] != '"') {
        if (s[i] == '\\' && i + 1 < s.size()) {
          step();
          if (s[i] == 'n' || s[i] == 'l' || s[i] == 'r') {
            text.push_back(' ');
            step();
            continue;
          }
        }
        text.push_back(s[i]);
        step();
      }
      if (i >= s.size()) return std::unexpected(make_error(file, here, "unterminated string"));
      step();
      out.push_back({DotToken::Kind::kString, text, here});
      continue;
    }
    if (c == '-' && i + 1 < s.size() && (s[i + 1] == '>' || s[i + 1] == '-')) {
      out.push_back({DotToken::Kind::kPunct, std::string(s.substr(i, 2)), here});
      step();
      step();
      continue;
    }
    if (std::string_view("{}[]=;,:").find(c) != std::string_view::npos) {
      out.push_back({DotToken::Kind::kPunct, std::string(1, c), here});
      step();
      continue;
    }
    std::string text;
    while (i < s.size()) {
      const char d = s[i];
      if (std::isspace(static_cast<unsigned char>(d)) || d == '"' ||
          std::string_view("{}[]=;,:").find(d) != std::string_view::npos ||
          (d == '-' && i + 1 < s.size() && (s[i + 1] == '>' || s[i + 1] == '-'))) {
        break;
      }
      text.push_back(d);
      step();
    }
    if (text.empty()) {
      return std::unexpected(make_error(file, here, fmt::format("unexpected character '{}'", c)));
    }
    out.push_back({DotToken::Kind::kId, text, here});
  }
  out.push_back({DotToken::Kind::kEnd, "", Location{line, column}});
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

using Attributes = std::map<std::string, std::string>;

struct RawNode {
  Attributes attrs;
  Location where;
  int order = 0;
};
struct RawEdge {
  std::string from, to;
  Attributes attrs;
  Location where;
};

class DotParser {
 public:
  DotParser(std::vector<DotToken> t, std::string file) : t_(std::move(t)), file_(std::move(file)) {}

  std::expected<PlanTree, Error> run();

 private:
  const DotToken& peek() const { return t_[std::min(pos_, t_.size() - 1)]; }
  bool punct(const char* p) const {
    return peek().kind == DotToken::Kind::kPunct && peek().text == p;
  }
  bool id_like() const {
    return peek().kind == DotToken::Kind::kId || peek().kind == DotToken::Kind::kString;
  }
  Error error_here(const std::string& what) const {
    const DotToken& t = peek();
    return make_error(
        file_, t.where,
        fmt::format("{}, found {}", what,
                    t.kind == DotToken::Kind::kEnd ? "end of file" : "'" + t.text + "'"));
  }
  std::expected<Attributes, Error> attr_list(Attributes base) {
    while (punct("[")) {
      ++pos_;
      while (!punct("]")) {
        if (!id_like()) return std::unexpected(error_here("expected an attribute name"));
        std::string key = lower(t_[pos_++].text);
        std::string value = "true";
        if (punct("=")) {
          ++pos_;
          if (!id_like()) return std::unexpected(error_here("expected an attribute value"));
          value = t_[pos_++].text;
        }
        base[key] = value;
        if (punct(",") || punct(";")) ++pos_;
      }
      ++pos_;
    }
    return base;
  }
  std::expected<void, Error> statements();

  std::vector<DotToken> t_;
  std::string file_;
  std::size_t pos_ = 0;
  Attributes node_defaults_, edge_defaults_;
  std::unordered_map<std::string, RawNode> nodes_;
  std::vector<std::string> node_order_;
  std::vector<RawEdge> edges_;

  RawNode& node(const std::string& id, Location where) {
    auto [it, fresh] = nodes_.try_emplace(id);
    if (fresh) {
      it->second.attrs = node_defaults_;
      it->second.where = where;
      it->second.order = static_cast<int>(node_order_.size());
      node_order_.push_back(id);
    }
    return it->second;
  }
};

std::expected<void, Error> DotParser::statements() {
  while (!punct("}")) {
    if (peek().kind == DotToken::Kind::kEnd) return std::unexpected(error_here("expected '}'"));
    if (punct(";") || punct(",")) {
      ++pos_;
      continue;
    }
    if (punct("{")) {  // anonymous subgraph: read flat
      ++pos_;
      if (auto s = statements(); !s) return s;
      ++pos_;
      continue;
    }
    if (!id_like()) return std::unexpected(error_here("expected a statement"));
    const DotToken first = t_[pos_++];
    const std::string word = lower(first.text);
    if (first.kind == DotToken::Kind::kId && word == "subgraph") {
      if (id_like()) ++pos_;
      if (!punct("{")) return std::unexpected(error_here("expected '{' after 'subgraph'"));
      ++pos_;
      if (auto s = statements(); !s) return s;
      ++pos_;
      continue;
    }
    if (first.kind == DotToken::Kind::kId &&
        (word == "node" || word == "edge" || word == "graph")) {
      auto a = attr_list({});
      if (!a) return std::unexpected(a.error());
      Attributes& target = word == "node" ? node_defaults_ : edge_defaults_;
      if (word != "graph") {
        for (auto& [k, v] : *a) target[k] = v;
      }
      continue;
    }
    if (punct("=")) {  // graph attribute
      ++pos_;
      if (!id_like()) return std::unexpected(error_here("expected a value"));
      ++pos_;
      continue;
    }
    if (punct(":")) {  // port: ignore "id:port"
      ++pos_;
      if (id_like()) ++pos_;
    }
    std::vector<std::pair<std::string, Location>> chain{{first.text, first.where}};
    while (punct("->") || punct("--")) {
      ++pos_;
      if (!id_like()) return std::unexpected(error_here("expected a node id after '->'"));
      chain.emplace_back(t_[pos_].text, t_[pos_].where);
      ++pos_;
      if (punct(":")) {
        ++pos_;
        if (id_like()) ++pos_;
      }
    }
    if (chain.size() == 1) {
      RawNode& n = node(first.text, first.where);
      auto a = attr_list(n.attrs);
      if (!a) return std::unexpected(a.error());
      n.attrs = std::move(*a);
    } else {
      auto a = attr_list(edge_defaults_);
      if (!a) return std::unexpected(a.error());
      for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
        node(chain[k].first, chain[k].second);
        node(chain[k + 1].first, chain[k + 1].second);
        edges_.push_back(RawEdge{chain[k].first, chain[k + 1].first, *a, chain[k].second});
      }
    }
  }
  return {};
}

// Which outcome an observation edge label stands for: 1 true, 0 false, -1 unknown.
int outcome_of(const std::string& raw) {
  const std::string l = lower(trim(raw));
  if (l == "true" || l == "t" || l == "yes" || l == "y" || l == "1" || l == "+") return 1;
  if (l == "false" || l == "f" || l == "no" || l == "n" || l == "0" || l == "-") return 0;
  if (l.rfind("not", 0) == 0 || l.rfind("!", 0) == 0 || l.rfind("~", 0) == 0 ||
      l.rfind("\xc2\xac", 0) == 0 || l.rfind("(not", 0) == 0) {
    return 0;
  }
  return l.empty() ? -1 : 1;
}

// "(move a b)", "move(a,b)", "move a b" -> name, args.
std::vector<std::string> split_label(const std::string& label) {
  std::vector<std::string> words;
  std::string cur;
  for (char c : label) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '(' || c == ')' || c == ',') {
      if (!cur.empty()) words.push_back(lower(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) words.push_back(lower(cur));
  return words;
}

std::expected<PlanTree, Error> DotParser::run() {
  if (peek().kind == DotToken::Kind::kId && lower(peek().text) == "strict") ++pos_;
  if (!(peek().kind == DotToken::Kind::kId &&
        (lower(peek().text) == "digraph" || lower(peek().text) == "graph"))) {
    return std::unexpected(error_here("expected 'digraph'"));
  }
  ++pos_;
  if (id_like()) ++pos_;
  if (!punct("{")) return std::unexpected(error_here("expected '{'"));
  ++pos_;
  if (auto s = statements(); !s) return std::unexpected(s.error());
  ++pos_;

  PlanTree plan;
  std::unordered_map<std::string, int> index;
  for (const std::string& id : node_order_) {
    index[id] = static_cast<int>(plan.nodes.size());
    const RawNode& raw = nodes_.at(id);
    PlanNode n;
    n.id = id;
    const std::string label = raw.attrs.contains("label") ? trim(raw.attrs.at("label")) : id;
    const std::string shape = raw.attrs.contains("shape") ? lower(raw.attrs.at("shape")) : "";
    const bool goal = lower(label) == "goal!" || lower(label) == "goal" ||
                      (raw.attrs.contains("peripheries") && raw.attrs.at("peripheries") == "2");
    if (goal) {
      n.kind = PlanNode::Kind::kGoal;
    } else {
      n.kind = (shape == "box" || shape == "rect" || shape == "rectangle" || shape == "square")
                   ? PlanNode::Kind::kObserve
                   : PlanNode::Kind::kAction;
      std::vector<std::string> words = split_label(label);
      if (words.empty()) {
        return std::unexpected(make_error(file_, raw.where,
                                          fmt::format("node '{}' has an empty "
                                                      "label",
                                                      id)));
      }
      n.action = words[0];
      n.args.assign(words.begin() + 1, words.end());
    }
    plan.nodes.push_back(std::move(n));
  }
  std::vector<int> in_degree(plan.nodes.size(), 0);
  std::vector<int> out_count(plan.nodes.size(), 0);
  for (const RawEdge& e : edges_) {
    const int from = index.at(e.from);
    const int to = index.at(e.to);
    PlanNode& n = plan.nodes[static_cast<std::size_t>(from)];
    ++in_degree[static_cast<std::size_t>(to)];
    ++out_count[static_cast<std::size_t>(from)];
    switch (n.kind) {
      case PlanNode::Kind::kGoal:
        return std::unexpected(
            make_error(file_, e.where, fmt::format("goal node '{}' has an out-edge", e.from)));
      case PlanNode::Kind::kAction:
        if (n.next >= 0) {
          return std::unexpected(make_error(
              file_, e.where,
              fmt::format("action node '{}' has more than one out-edge (only observation "
                          "nodes, drawn as boxes, may branch)",
                          e.from)));
        }
        n.next = to;
        break;
      case PlanNode::Kind::kObserve: {
        const std::string label = e.attrs.contains("label") ? e.attrs.at("label") : "";
        const int outcome = outcome_of(label);
        if (outcome < 0) {
          return std::unexpected(make_error(
              file_, e.where,
              fmt::format("edge from observation node '{}' has no label saying which outcome "
                          "it follows",
                          e.from)));
        }
        int& slot = outcome == 1 ? n.if_true : n.if_false;
        if (slot >= 0) {
          return std::unexpected(
              make_error(file_, e.where,
                         fmt::format("observation node '{}' has two '{}' branches", e.from,
                                     outcome == 1 ? "true" : "false")));
        }
        slot = to;
        break;
      }
    }
  }
  int root = -1;
  for (std::size_t i = 0; i < plan.nodes.size(); ++i) {
    if (in_degree[i] != 0) continue;
    if (root >= 0) {
      return std::unexpected(make_error(
          file_, nodes_.at(plan.nodes[i].id).where,
          fmt::format("several nodes without in-edges ('{}' and '{}'): cannot tell the root",
                      plan.nodes[static_cast<std::size_t>(root)].id, plan.nodes[i].id)));
    }
    root = static_cast<int>(i);
  }
  if (root < 0 && !plan.nodes.empty()) {
    return std::unexpected(make_error(file_, {}, "every node has an in-edge: no root"));
  }
  plan.root = root;
  return plan;
}

}  // namespace

std::expected<PlanTree, Error> read_dot_plan(std::string_view text, const std::string& file) {
  auto tokens = dot_tokens(text, file);
  if (!tokens) return std::unexpected(tokens.error());
  return DotParser(std::move(*tokens), file).run();
}

}  // namespace kvp::pddl
