#include "knowledge/parser.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "knowledge/lexer.h"

namespace kvp::knowledge {
namespace {

// Recursion depth limit: nested parentheses beyond it are an error, not a stack overflow.
constexpr int kMaxDepth = 200;

struct ParseError {
  Error error;
};

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string file)
      : toks_(std::move(tokens)), file_(std::move(file)) {}

  ast::Domain domain() {
    ast::Domain d;
    d.file = file_;
    d.loc = loc();
    expect_word("domain");
    d.name = expect(TokenKind::kIdent, "a domain name").text;
    while (!at(TokenKind::kEnd)) {
      if (is_section("types")) {
        section();
        while (at(TokenKind::kIdent) && !at_section_start()) {
          d.types.push_back({cur().text, loc()});
          next();
          accept(TokenKind::kComma);
        }
      } else if (is_section("predicates")) {
        section();
        while (at(TokenKind::kIdent) && !at_section_start()) {
          d.predicates.push_back(decl(false));
          accept(TokenKind::kComma);
        }
      } else if (is_section("functions")) {
        section();
        while (at(TokenKind::kIdent) && !at_section_start()) {
          d.functions.push_back(decl(true));
          accept(TokenKind::kComma);
        }
      } else if (is_section("externs")) {
        section();
        while (at(TokenKind::kIdent) && !at_section_start()) {
          d.externs.push_back(decl(false));
          accept(TokenKind::kComma);
        }
      } else if (is_section("constants")) {
        section();
        typed_names(d.constants);
      } else if (is_word("action")) {
        d.actions.push_back(action());
      } else {
        fail(
            "expected 'types:', 'predicates:', 'functions:', 'externs:', 'constants:' or "
            "'action'");
      }
    }
    return d;
  }

  ast::Problem problem() {
    ast::Problem p;
    p.file = file_;
    p.loc = loc();
    expect_word("problem");
    p.name = expect(TokenKind::kIdent, "a problem name").text;
    expect_word("for");
    p.domain_loc = loc();
    p.domain_name = expect(TokenKind::kIdent, "a domain name").text;
    while (!at(TokenKind::kEnd)) {
      if (is_section("objects")) {
        section();
        typed_names(p.objects);
      } else if (is_section("init")) {
        section();
        while (!at(TokenKind::kEnd) && !at_section_start()) {
          p.init.push_back(init_item());
          accept(TokenKind::kComma);
        }
      } else if (is_section("goal")) {
        section();
        if (p.has_goal) fail("a problem has one 'goal:' section");
        p.goal = formula(0);
        p.has_goal = true;
      } else if (is_section("oracle")) {
        section();
        while (!at(TokenKind::kEnd) && !at_section_start()) {
          if (is_word("default")) {
            next();
            p.oracle_default = boolean();
          } else {
            p.oracle.push_back(oracle_rule());
          }
          accept(TokenKind::kComma);
        }
      } else {
        fail("expected 'objects:', 'init:', 'goal:' or 'oracle:'");
      }
    }
    if (!p.has_goal) fail("the problem has no 'goal:' section");
    return p;
  }

 private:
  const Token& cur() const { return toks_[pos_]; }
  const Token& peek(size_t k = 1) const { return toks_[std::min(pos_ + k, toks_.size() - 1)]; }
  bool at(TokenKind k) const { return cur().kind == k; }
  bool is_word(std::string_view w) const { return at(TokenKind::kIdent) && cur().text == w; }
  bool is_section(std::string_view w) const {
    return is_word(w) && peek().kind == TokenKind::kColon;
  }
  bool at_section_start() const {
    static const char* kWords[] = {"types",     "predicates", "functions", "externs",
                                   "constants", "objects",    "init",      "goal",
                                   "oracle",    "preconds",   "effects"};
    if (is_word("action") && peek().kind == TokenKind::kIdent) return true;
    for (const char* w : kWords)
      if (is_section(w)) return true;
    return false;
  }
  ast::Loc loc() const { return {cur().line, cur().column}; }
  void next() {
    if (pos_ + 1 < toks_.size()) ++pos_;
  }
  bool accept(TokenKind k) {
    if (!at(k)) return false;
    next();
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    std::string found =
        at(TokenKind::kEnd) ? std::string("end of input") : fmt::format("'{}'", cur().text);
    throw ParseError{
        Error{file_, cur().line, cur().column, fmt::format("{}, found {}", what, found)}};
  }
  const Token& expect(TokenKind k, std::string_view what) {
    if (!at(k)) fail(fmt::format("expected {}", what));
    const Token& t = cur();
    next();
    return t;
  }
  void expect_word(std::string_view w) {
    if (!is_word(w)) fail(fmt::format("expected '{}'", w));
    next();
  }
  void section() {
    next();
    next();
  }
  void enter() {
    if (++depth_ > kMaxDepth) fail("nesting too deep");
  }
  void leave() { --depth_; }

  bool boolean() {
    if (is_word("true")) {
      next();
      return true;
    }
    if (is_word("false")) {
      next();
      return false;
    }
    fail("expected 'true' or 'false'");
  }

  std::vector<ast::Param> params() {
    std::vector<ast::Param> ps;
    expect(TokenKind::kLParen, "'('");
    if (accept(TokenKind::kRParen)) return ps;
    while (true) {
      // `?a ?b : t` and `?a : t, ?b : t` are both accepted.
      std::vector<ast::Param> group;
      do {
        ast::Param p;
        p.loc = loc();
        p.var = expect(TokenKind::kVar, "a parameter '?name'").text;
        group.push_back(p);
      } while (at(TokenKind::kVar));
      expect(TokenKind::kColon, "':' and a type");
      ast::Loc tl = loc();
      std::string type = expect(TokenKind::kIdent, "a type name").text;
      for (auto& p : group) {
        p.type = type;
        p.type_loc = tl;
        ps.push_back(p);
      }
      if (accept(TokenKind::kRParen)) return ps;
      expect(TokenKind::kComma, "',' or ')'");
    }
  }

  ast::Decl decl(bool function) {
    ast::Decl d;
    d.loc = loc();
    d.name = expect(TokenKind::kIdent, "a name").text;
    if (at(TokenKind::kLParen)) d.params = params();
    if (function) {
      expect(TokenKind::kColon, "':' and the value type of the function");
      d.value_type_loc = loc();
      d.value_type = expect(TokenKind::kIdent, "a type name").text;
    }
    return d;
  }

  void typed_names(std::vector<ast::Constant>& out) {
    while (at(TokenKind::kIdent) && !at_section_start()) {
      std::vector<ast::Constant> group;
      while (at(TokenKind::kIdent)) {
        ast::Constant c;
        c.loc = loc();
        c.name = cur().text;
        next();
        group.push_back(c);
        accept(TokenKind::kComma);
      }
      expect(TokenKind::kColon, "':' and a type");
      ast::Loc tl = loc();
      std::string type = expect(TokenKind::kIdent, "a type name").text;
      for (auto& c : group) {
        c.type = type;
        c.type_loc = tl;
        out.push_back(c);
      }
    }
  }

  ast::Term term() {
    enter();
    ast::Term t;
    t.loc = loc();
    if (at(TokenKind::kVar)) {
      t.is_var = true;
      t.name = cur().text;
      next();
      leave();
      return t;
    }
    t.name = expect(TokenKind::kIdent, "a term").text;
    if (accept(TokenKind::kLParen)) {
      if (!accept(TokenKind::kRParen)) {
        while (true) {
          t.args.push_back(term());
          if (accept(TokenKind::kRParen)) break;
          expect(TokenKind::kComma, "',' or ')'");
        }
      }
    }
    leave();
    return t;
  }

  ast::Literal literal() {
    ast::Literal l;
    l.loc = loc();
    if (accept(TokenKind::kBang)) l.negated = true;
    l.atom = term();
    if (l.atom.is_var) {
      throw ParseError{Error{file_, l.atom.loc.line, l.atom.loc.column,
                             "expected a predicate or function application, found a variable"}};
    }
    if (!l.negated && at(TokenKind::kEq)) {
      next();
      l.value = term();
    } else if (!l.negated && at(TokenKind::kNeq)) {
      fail("'!=' is not allowed inside K(...): write !K(f = v)");
    }
    return l;
  }

  ast::Formula formula(int) {
    enter();
    ast::Formula first = primary();
    if (!at(TokenKind::kAmp)) {
      leave();
      return first;
    }
    ast::Formula f;
    f.kind = ast::Formula::Kind::kAnd;
    f.loc = first.loc;
    f.children.push_back(std::move(first));
    while (accept(TokenKind::kAmp)) f.children.push_back(primary());
    leave();
    return f;
  }

  ast::Formula query(ast::Formula::Kind k, ast::Loc l) {
    ast::Formula f;
    f.kind = k;
    f.loc = l;
    next();  // keyword
    expect(TokenKind::kLParen, "'('");
    using K = ast::Formula::Kind;
    if (k == K::kKv || k == K::kNotKv || k == K::kExtern || k == K::kExternStar) {
      f.term = term();
      if (f.term.is_var) {
        throw ParseError{Error{file_, f.term.loc.line, f.term.loc.column,
                               "expected an application, found a variable"}};
      }
    } else {
      f.lit = literal();
    }
    expect(TokenKind::kRParen, "')'");
    return f;
  }

  ast::Formula primary() {
    enter();
    using K = ast::Formula::Kind;
    ast::Loc l = loc();
    ast::Formula f;
    bool neg = false;
    if (at(TokenKind::kBang)) {
      neg = true;
      next();
    }
    auto kw = [&](std::string_view w) { return is_word(w) && peek().kind == TokenKind::kLParen; };
    if (kw("K")) {
      f = query(neg ? K::kNotK : K::kK, l);
    } else if (kw("Kw")) {
      f = query(neg ? K::kNotKw : K::kKw, l);
    } else if (kw("Kv")) {
      f = query(neg ? K::kNotKv : K::kKv, l);
    } else if (neg) {
      fail("expected K(...), Kw(...) or Kv(...) after '!'");
    } else if (kw("extern")) {
      f = query(K::kExtern, l);
    } else if (is_word("extern") && peek().kind == TokenKind::kStar) {
      next();
      f = query(K::kExternStar, l);
    } else if (kw("forallK")) {
      f.kind = K::kForallK;
      f.loc = l;
      next();
      f.vars = params();
      if (f.vars.empty()) fail("forallK needs at least one variable");
      expect(TokenKind::kLParen, "'(' opening the body of forallK");
      f.children.push_back(formula(0));
      if (accept(TokenKind::kImplies)) f.children.push_back(formula(0));
      expect(TokenKind::kRParen, "')'");
    } else if (is_word("true") && peek().kind != TokenKind::kLParen) {
      f.kind = K::kTrue;
      f.loc = l;
      next();
    } else if (at(TokenKind::kLParen)) {
      next();
      f = formula(0);
      expect(TokenKind::kRParen, "')'");
    } else if (at(TokenKind::kVar) || at(TokenKind::kIdent)) {
      f.loc = l;
      f.term = term();
      if (accept(TokenKind::kEq)) {
        f.kind = K::kEq;
      } else if (accept(TokenKind::kNeq)) {
        f.kind = K::kNeq;
      } else {
        throw ParseError{Error{file_, l.line, l.column,
                               fmt::format("expected a query (K, !K, Kw, !Kw, Kv, !Kv, extern, "
                                           "extern*, forallK, '=' or '!='), found '{}'",
                                           f.term.name)}};
      }
      f.rhs = term();
    } else {
      fail("expected a query (K, !K, Kw, !Kw, Kv, !Kv, extern, extern*, forallK)");
    }
    leave();
    return f;
  }

  std::vector<ast::Effect> effect_group() {
    if (at(TokenKind::kLParen)) {
      next();
      std::vector<ast::Effect> body = effects();
      expect(TokenKind::kRParen, "')'");
      return body;
    }
    std::vector<ast::Effect> body;
    body.push_back(effect());
    return body;
  }

  ast::Effect effect() {
    enter();
    ast::Effect e;
    e.loc = loc();
    bool add = is_word("add"), del = is_word("del");
    if ((add || del) && peek().kind == TokenKind::kLParen) {
      e.kind = add ? ast::Effect::Kind::kAdd : ast::Effect::Kind::kDel;
      next();
      next();
      e.db_loc = loc();
      e.db = expect(TokenKind::kIdent, "a database (Kf, Kw or Kv)").text;
      if (e.db != "Kf" && e.db != "Kw" && e.db != "Kv") {
        throw ParseError{Error{file_, e.db_loc.line, e.db_loc.column,
                               fmt::format("unknown database '{}': expected Kf, Kw or Kv", e.db)}};
      }
      expect(TokenKind::kComma, "','");
      e.lit = literal();
      expect(TokenKind::kRParen, "')'");
    } else if (is_word("forall") && peek().kind == TokenKind::kLParen) {
      e.kind = ast::Effect::Kind::kForall;
      next();
      e.vars = params();
      if (e.vars.empty()) fail("forall needs at least one variable");
      e.body = effect_group();
    } else {
      e.kind = ast::Effect::Kind::kWhen;
      e.cond = formula(0);
      expect(TokenKind::kImplies, "'=>' after the condition of a conditional effect");
      e.body = effect_group();
    }
    leave();
    return e;
  }

  std::vector<ast::Effect> effects() {
    std::vector<ast::Effect> out;
    if (at(TokenKind::kEnd) || at_section_start() || at(TokenKind::kRParen)) return out;
    if (is_word("none")) {
      next();
      return out;
    }
    out.push_back(effect());
    while (accept(TokenKind::kComma)) out.push_back(effect());
    return out;
  }

  ast::Action action() {
    ast::Action a;
    a.loc = loc();
    expect_word("action");
    a.name = expect(TokenKind::kIdent, "an action name").text;
    a.params = params();
    if (!is_section("preconds")) fail("expected 'preconds:'");
    section();
    if (at(TokenKind::kEnd) || is_section("effects")) {
      a.pre.kind = ast::Formula::Kind::kTrue;
      a.pre.loc = loc();
    } else {
      a.pre = formula(0);
    }
    if (!is_section("effects")) fail("expected '&' or 'effects:'");
    section();
    a.effects = effects();
    if (!at(TokenKind::kEnd) && !at_section_start()) fail("expected ',' or the next 'action'");
    return a;
  }

  ast::InitItem init_item() {
    ast::InitItem it;
    it.loc = loc();
    auto kw = [&](std::string_view w) { return is_word(w) && peek().kind == TokenKind::kLParen; };
    if (kw("K")) {
      it.kind = ast::InitItem::Kind::kK;
      next();
      next();
      it.lits.push_back(literal());
    } else if (kw("Kw")) {
      it.kind = ast::InitItem::Kind::kKw;
      next();
      next();
      it.lits.push_back(literal());
    } else if (kw("Kv")) {
      it.kind = ast::InitItem::Kind::kKv;
      next();
      next();
      it.term = term();
      if (it.term.is_var) fail("expected a function term");
    } else if (kw("Kx")) {
      it.kind = ast::InitItem::Kind::kKx;
      next();
      next();
      it.lits.push_back(literal());
      while (accept(TokenKind::kBar)) it.lits.push_back(literal());
      if (it.lits.size() < 2) fail("Kx needs two or more literals separated by '|'");
    } else {
      fail("expected K(...), Kw(...), Kv(...) or Kx(...) in 'init:'");
    }
    expect(TokenKind::kRParen, "')'");
    return it;
  }

  ast::OracleRule oracle_rule() {
    ast::OracleRule r;
    r.loc = loc();
    r.atom = term();
    if (r.atom.is_var) fail("expected an extern application");
    expect(TokenKind::kEq, "'=' and 'true' or 'false'");
    r.value = boolean();
    if (is_word("when")) {
      next();
      r.when = formula(0);
    }
    if (is_word("payload")) {
      next();
      r.payload = expect(TokenKind::kString, "a payload string").text;
    }
    return r;
  }

  std::vector<Token> toks_;
  std::string file_;
  size_t pos_ = 0;
  int depth_ = 0;
};

template <typename T, typename F>
std::expected<T, Error> run(std::string_view text, const std::string& file, F&& f) {
  auto toks = tokenize(text, file);
  if (!toks) return std::unexpected(toks.error());
  try {
    Parser p(std::move(*toks), file);
    return f(p);
  } catch (const ParseError& e) {
    return std::unexpected(e.error);
  }
}

}  // namespace

std::expected<ast::Domain, Error> parse_domain(std::string_view text, const std::string& file) {
  return run<ast::Domain>(text, file, [](Parser& p) { return p.domain(); });
}

std::expected<ast::Problem, Error> parse_problem(std::string_view text, const std::string& file) {
  return run<ast::Problem>(text, file, [](Parser& p) { return p.problem(); });
}

std::expected<std::string, Error> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected(Error{path, 0, 0, "cannot open file"});
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace kvp::knowledge
