#include "knowledge/pddl/parser.h"

#include <fmt/core.h>

#include <utility>
#include <vector>

#include "knowledge/pddl/lexer.h"

namespace kvp::pddl {
namespace {

// Every recursive parse_* call opens a parenthesis first, so bounding the open parentheses
// bounds the recursion (and the depth of every AST, hence of every later formula walk in the
// checker, grounder and translator) instead of overflowing the stack on hostile input. The
// suite's deepest file nests 7 levels; the KVP parser has the same bound.
constexpr std::size_t kMaxDepth = kMaxParseDepth;

// Recursive descent over the token list. Each parse_* returns std::expected so the first
// error propagates unchanged to the caller; `open_` remembers where each pending '(' was,
// which turns "unexpected end of file" into a message that points at the unclosed paren.
class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string file)
      : tokens_(std::move(tokens)), file_(std::move(file)) {}

  std::expected<Domain, Error> domain();
  std::expected<Problem, Error> problem();

 private:
  using Status = std::expected<void, Error>;

  const Token& peek(std::size_t ahead = 0) const {
    const std::size_t k = pos_ + ahead;
    return k < tokens_.size() ? tokens_[k] : tokens_.back();
  }
  bool at_lparen() const { return peek().kind == Token::Kind::kLParen; }
  bool at_rparen() const { return peek().kind == Token::Kind::kRParen; }
  bool at_symbol() const { return peek().kind == Token::Kind::kSymbol; }

  std::string describe(const Token& t) const {
    switch (t.kind) {
      case Token::Kind::kLParen:
        return "'('";
      case Token::Kind::kRParen:
        return "')'";
      case Token::Kind::kSymbol:
        return fmt::format("'{}'", t.text);
      case Token::Kind::kEnd:
        break;
    }
    return "end of file";
  }

  Error error_here(const std::string& what) const {
    const Token& t = peek();
    if (t.kind == Token::Kind::kEnd && !open_.empty()) {
      const Location o = open_.back();
      return make_error(file_, t.where,
                        fmt::format("{}: unexpected end of file ('(' at {}:{} is never closed)",
                                    what, o.line, o.column));
    }
    return make_error(file_, t.where, fmt::format("{}, found {}", what, describe(t)));
  }
  Error error_at(Location where, std::string message) const {
    return make_error(file_, where, std::move(message));
  }

  std::expected<Location, Error> lparen(const char* context) {
    if (!at_lparen()) return std::unexpected(error_here(fmt::format("expected '(' {}", context)));
    const Location where = peek().where;
    if (open_.size() >= kMaxDepth) {
      return std::unexpected(error_at(
          where, fmt::format("nesting too deep: more than {} open parentheses", kMaxDepth)));
    }
    open_.push_back(where);
    ++pos_;
    return where;
  }
  Status rparen(const char* context) {
    if (!at_rparen()) return std::unexpected(error_here(fmt::format("expected ')' {}", context)));
    if (!open_.empty()) open_.pop_back();
    ++pos_;
    return {};
  }
  std::expected<Token, Error> symbol(const char* what) {
    if (!at_symbol()) return std::unexpected(error_here(fmt::format("expected {}", what)));
    return tokens_[pos_++];
  }
  Status keyword(const char* word) {
    if (!at_symbol() || peek().text != word) {
      return std::unexpected(error_here(fmt::format("expected '{}'", word)));
    }
    ++pos_;
    return {};
  }
  std::expected<std::vector<TypedName>, Error> typed_list(const char* what);
  std::expected<Term, Error> term();
  std::expected<Atom, Error> atom_after_lparen(Location where);
  std::expected<Atom, Error> atom(const char* context);
  std::expected<Literal, Error> literal(const char* context);
  std::expected<Formula, Error> formula();
  std::expected<Effect, Error> effect();
  std::expected<Action, Error> action(Location where);
  Status sensor(Location where, std::vector<Action>& out);
  Status init_group(const std::string& head, Location where, std::vector<InitElement>& out);
  Status types(Domain& d);
  Status predicates(Domain& d);
  Status init_element(std::vector<InitElement>& out);

  std::vector<Token> tokens_;
  std::string file_;
  std::size_t pos_ = 0;
  std::vector<Location> open_;
};

std::expected<std::vector<TypedName>, Error> Parser::typed_list(const char* what) {
  std::vector<TypedName> out;
  std::size_t untyped_from = 0;
  while (!at_rparen()) {
    if (!at_symbol()) return std::unexpected(error_here(fmt::format("expected {}", what)));
    Token t = tokens_[pos_++];
    if (t.text == "-") {
      if (at_lparen()) {
        return std::unexpected(
            error_here("'either' types are not supported; expected a type name"));
      }
      auto type = symbol("a type name after '-'");
      if (!type) return std::unexpected(type.error());
      if (untyped_from == out.size()) {
        return std::unexpected(error_at(t.where, fmt::format("'-' without a preceding {}", what)));
      }
      for (std::size_t k = untyped_from; k < out.size(); ++k) {
        out[k].type = type->text;
        out[k].type_where = type->where;
      }
      untyped_from = out.size();
      continue;
    }
    out.push_back(TypedName{t.text, "object", t.where, t.where});
  }
  return out;
}

std::expected<Term, Error> Parser::term() {
  if (!at_symbol()) return std::unexpected(error_here("expected a term (variable or name)"));
  const Token& t = tokens_[pos_++];
  return Term{t.text, !t.text.empty() && t.text[0] == '?', t.where};
}

std::expected<Atom, Error> Parser::atom_after_lparen(Location where) {
  auto name = symbol("a predicate name");
  if (!name) return std::unexpected(name.error());
  Atom a{name->text, {}, where};
  while (!at_rparen()) {
    auto t = term();
    if (!t) return std::unexpected(t.error());
    a.args.push_back(std::move(*t));
  }
  if (auto r = rparen("closing the atom"); !r) return std::unexpected(r.error());
  return a;
}

// Names that are operators, never predicates: seeing one where an atom is required is an
// error, which is how nested constructs such as a `oneof` inside a `oneof` are reported.
bool is_operator(const std::string& s) {
  return s == "and" || s == "or" || s == "not" || s == "oneof" || s == "unknown" || s == "when" ||
         s == "imply" || s == "forall" || s == "exists" || s == "invariant" ||
         s == "at-least-one" || s == "at-most-one" || s == "exactly-one";
}

std::expected<Atom, Error> Parser::atom(const char* context) {
  auto where = lparen(context);
  if (!where) return std::unexpected(where.error());
  if (at_symbol() && is_operator(peek().text)) {
    return std::unexpected(
        error_here(fmt::format("expected an atom {}, found operator '{}'", context, peek().text)));
  }
  return atom_after_lparen(*where);
}

std::expected<Literal, Error> Parser::literal(const char* context) {
  if (!at_lparen())
    return std::unexpected(error_here(fmt::format("expected a literal {}", context)));
  if (peek(1).kind == Token::Kind::kSymbol && peek(1).text == "not") {
    const Location where = peek().where;
    if (auto l = lparen(context); !l) return std::unexpected(l.error());
    ++pos_;  // "not"
    auto a = atom(context);
    if (!a) return std::unexpected(a.error());
    if (auto r = rparen("closing 'not'"); !r) return std::unexpected(r.error());
    return Literal{std::move(*a), false, where};
  }
  if (peek(1).kind == Token::Kind::kSymbol && is_operator(peek(1).text)) {
    return std::unexpected(error_at(
        peek().where, fmt::format("expected a literal {}, found '({}'", context, peek(1).text)));
  }
  auto a = atom(context);
  if (!a) return std::unexpected(a.error());
  const Location where = a->where;
  return Literal{std::move(*a), true, where};
}

std::expected<Formula, Error> Parser::formula() {
  auto where = lparen("starting a formula");
  if (!where) return std::unexpected(where.error());
  Formula f;
  f.where = *where;
  if (at_rparen()) {  // `()` is the empty conjunction
    if (auto r = rparen(""); !r) return std::unexpected(r.error());
    return f;
  }
  if (!at_symbol()) return std::unexpected(error_here("expected an operator or predicate name"));
  const std::string head = peek().text;
  if (head == "and" || head == "or" || head == "not" || head == "imply") {
    ++pos_;
    f.kind = head == "and"   ? Formula::Kind::kAnd
             : head == "or"  ? Formula::Kind::kOr
             : head == "not" ? Formula::Kind::kNot
                             : Formula::Kind::kImply;
    while (!at_rparen()) {
      auto c = formula();
      if (!c) return std::unexpected(c.error());
      f.children.push_back(std::move(*c));
    }
    const std::size_t n = f.children.size();
    if (f.kind == Formula::Kind::kNot && n != 1) {
      return std::unexpected(error_at(f.where, fmt::format("'not' takes 1 argument, got {}", n)));
    }
    if (f.kind == Formula::Kind::kImply && n != 2) {
      return std::unexpected(
          error_at(f.where, fmt::format("'imply' takes 2 arguments, got {}", n)));
    }
    if (auto r = rparen(""); !r) return std::unexpected(r.error());
    return f;
  }
  if (head == "forall" || head == "exists") {
    return std::unexpected(error_here("quantified formulas are not supported"));
  }
  if (is_operator(head)) {
    return std::unexpected(error_here(fmt::format("'{}' is not allowed in a formula", head)));
  }
  auto a = atom_after_lparen(*where);
  if (!a) return std::unexpected(a.error());
  f.kind = Formula::Kind::kAtom;
  f.atom = std::move(*a);
  return f;
}

std::expected<Effect, Error> Parser::effect() {
  auto where = lparen("starting an effect");
  if (!where) return std::unexpected(where.error());
  Effect e;
  e.where = *where;
  if (at_rparen()) {
    if (auto r = rparen(""); !r) return std::unexpected(r.error());
    return e;  // empty conjunction
  }
  if (!at_symbol()) return std::unexpected(error_here("expected an operator or predicate name"));
  const std::string head = peek().text;
  if (head == "and") {
    ++pos_;
    while (!at_rparen()) {
      auto c = effect();
      if (!c) return std::unexpected(c.error());
      e.children.push_back(std::move(*c));
    }
    if (auto r = rparen(""); !r) return std::unexpected(r.error());
    return e;
  }
  if (head == "when") {
    ++pos_;
    e.kind = Effect::Kind::kWhen;
    auto c = formula();
    if (!c) return std::unexpected(c.error());
    e.condition = std::move(*c);
    auto body = effect();
    if (!body) return std::unexpected(body.error());
    e.children.push_back(std::move(*body));
    if (auto r = rparen("closing 'when' (it takes a condition and one effect)"); !r) {
      return std::unexpected(r.error());
    }
    return e;
  }
  if (head == "not") {
    ++pos_;
    auto a = atom("in a negative effect");
    if (!a) return std::unexpected(a.error());
    if (auto r = rparen("closing 'not'"); !r) return std::unexpected(r.error());
    e.kind = Effect::Kind::kLiteral;
    e.literal = Literal{std::move(*a), false, *where};
    return e;
  }
  if (head == "forall") return std::unexpected(error_here("'forall' effects are not supported"));
  if (head == "oneof" || head == "probabilistic") {
    return std::unexpected(error_at(
        peek().where,
        fmt::format(
            "'{}' in an effect makes actions non-deterministic (FOND / probabilistic planning), "
            "which is out of scope: kvp-plan plans for deterministic actions with an uncertain "
            "initial state and sensing (contingent planning)",
            head)));
  }
  if (is_operator(head)) {
    return std::unexpected(error_here(fmt::format("'{}' is not allowed in an effect", head)));
  }
  auto a = atom_after_lparen(*where);
  if (!a) return std::unexpected(a.error());
  e.kind = Effect::Kind::kLiteral;
  e.literal = Literal{std::move(*a), true, *where};
  return e;
}

std::expected<Action, Error> Parser::action(Location where) {
  auto name = symbol("an action name");
  if (!name) return std::unexpected(name.error());
  Action a;
  a.name = name->text;
  a.where = where;
  while (!at_rparen()) {
    auto key = symbol("an action keyword (:parameters, :precondition, :effect, :observe)");
    if (!key) return std::unexpected(key.error());
    if (key->text == ":parameters") {
      if (auto l = lparen("opening the parameter list"); !l) return std::unexpected(l.error());
      auto params = typed_list("a parameter");
      if (!params) return std::unexpected(params.error());
      a.params = std::move(*params);
      if (auto r = rparen("closing the parameter list"); !r) return std::unexpected(r.error());
    } else if (key->text == ":precondition") {
      auto f = formula();
      if (!f) return std::unexpected(f.error());
      a.precondition = std::move(*f);
    } else if (key->text == ":effect") {
      auto e = effect();
      if (!e) return std::unexpected(e.error());
      a.effect = std::move(*e);
    } else if (key->text == ":observe") {
      auto o = atom("after ':observe'");
      if (!o) return std::unexpected(o.error());
      a.observe = std::move(*o);
      if (at_lparen()) {
        return std::unexpected(error_here("':observe' takes exactly one atom; expected ')'"));
      }
    } else {
      return std::unexpected(
          error_at(key->where, fmt::format("unknown action keyword '{}'", key->text)));
    }
  }
  if (auto r = rparen("closing the action"); !r) return std::unexpected(r.error());
  return a;
}

// The GPT / K-replanner / PO-PRP sensing form: `(:sensor NAME :parameters (...) :condition F
// :sensed A1 ... An)`. Each sensed atom becomes one CLG sensing action, precondition F and
// `:observe Ai`: named NAME when n = 1, NAME-1 ... NAME-n otherwise. This is how PO-PRP
// reads such sensors (an explicit sensing step) and gives the same task as the CLG form.
Parser::Status Parser::sensor(Location where, std::vector<Action>& out) {
  auto name = symbol("a sensor name");
  if (!name) return std::unexpected(name.error());
  Action base;
  base.name = name->text;
  base.where = where;
  std::vector<Atom> sensed;
  while (!at_rparen()) {
    auto key = symbol("a sensor keyword (:parameters, :condition, :sensed)");
    if (!key) return std::unexpected(key.error());
    if (key->text == ":parameters") {
      if (auto l = lparen("opening the parameter list"); !l) return std::unexpected(l.error());
      auto params = typed_list("a parameter");
      if (!params) return std::unexpected(params.error());
      base.params = std::move(*params);
      if (auto r = rparen("closing the parameter list"); !r) return std::unexpected(r.error());
    } else if (key->text == ":condition" || key->text == ":precondition") {
      auto f = formula();
      if (!f) return std::unexpected(f.error());
      base.precondition = std::move(*f);
    } else if (key->text == ":sensed" || key->text == ":sense" || key->text == ":observe") {
      // One atom, or `(and A1 ... An)`, or several atoms in a row.
      if (at_lparen() && peek(1).kind == Token::Kind::kSymbol && peek(1).text == "and") {
        if (auto l = lparen(""); !l) return std::unexpected(l.error());
        ++pos_;
        while (!at_rparen()) {
          auto a = atom("sensed by a sensor");
          if (!a) return std::unexpected(a.error());
          sensed.push_back(std::move(*a));
        }
        if (auto r = rparen("closing 'and'"); !r) return std::unexpected(r.error());
      } else {
        do {
          auto a = atom("sensed by a sensor");
          if (!a) return std::unexpected(a.error());
          sensed.push_back(std::move(*a));
        } while (at_lparen());
      }
    } else {
      return std::unexpected(
          error_at(key->where, fmt::format("unknown sensor keyword '{}'", key->text)));
    }
  }
  if (auto r = rparen("closing the sensor"); !r) return std::unexpected(r.error());
  if (sensed.empty()) return std::unexpected(error_at(where, "a sensor without ':sensed' atoms"));
  for (std::size_t k = 0; k < sensed.size(); ++k) {
    Action a = base;
    if (sensed.size() > 1) a.name = fmt::format("{}-{}", base.name, k + 1);
    a.observe = std::move(sensed[k]);
    out.push_back(std::move(a));
  }
  return {};
}

Parser::Status Parser::types(Domain& d) {
  auto list = typed_list("a type name");
  if (!list) return std::unexpected(list.error());
  for (auto& t : *list) d.types.push_back(TypeDecl{t.name, t.type, t.where, t.type_where});
  return {};
}

Parser::Status Parser::predicates(Domain& d) {
  while (!at_rparen()) {
    auto where = lparen("opening a predicate declaration");
    if (!where) return std::unexpected(where.error());
    auto name = symbol("a predicate name");
    if (!name) return std::unexpected(name.error());
    auto params = typed_list("a parameter");
    if (!params) return std::unexpected(params.error());
    d.predicates.push_back(PredicateDecl{name->text, std::move(*params), *where});
    if (auto r = rparen("closing the predicate declaration"); !r) return r;
  }
  return {};
}

std::expected<Domain, Error> Parser::domain() {
  Domain d;
  d.file = file_;
  auto where = lparen("at the start of the domain");
  if (!where) return std::unexpected(where.error());
  d.where = *where;
  if (auto k = keyword("define"); !k) return std::unexpected(k.error());
  if (auto l = lparen("before 'domain'"); !l) return std::unexpected(l.error());
  if (auto k = keyword("domain"); !k) return std::unexpected(k.error());
  auto name = symbol("the domain name");
  if (!name) return std::unexpected(name.error());
  d.name = name->text;
  if (auto r = rparen("after the domain name"); !r) return std::unexpected(r.error());
  while (!at_rparen()) {
    auto section = lparen("opening a domain section");
    if (!section) return std::unexpected(section.error());
    auto key = symbol("a section keyword");
    if (!key) return std::unexpected(key.error());
    const std::string& k = key->text;
    if (k == ":requirements") {
      while (at_symbol()) d.requirements.push_back(tokens_[pos_++].text);
    } else if (k == ":types") {
      d.has_types_section = true;
      if (auto s = types(d); !s) return std::unexpected(s.error());
    } else if (k == ":constants") {
      auto list = typed_list("a constant name");
      if (!list) return std::unexpected(list.error());
      d.constants.insert(d.constants.end(), list->begin(), list->end());
    } else if (k == ":predicates") {
      if (auto s = predicates(d); !s) return std::unexpected(s.error());
    } else if (k == ":action") {
      auto a = action(*section);
      if (!a) return std::unexpected(a.error());
      d.actions.push_back(std::move(*a));
      continue;  // action() consumed the closing paren
    } else if (k == ":sensor") {
      if (auto s = sensor(*section, d.actions); !s) return std::unexpected(s.error());
      continue;  // sensor() consumed the closing paren
    } else {
      return std::unexpected(error_at(
          key->where,
          fmt::format("unsupported domain section '{}' (see knowledge/pddl/README.md)", k)));
    }
    if (auto r = rparen("closing the section"); !r) return std::unexpected(r.error());
  }
  if (auto r = rparen("closing the domain"); !r) return std::unexpected(r.error());
  if (peek().kind != Token::Kind::kEnd) {
    return std::unexpected(error_here("expected end of file after the domain"));
  }
  return d;
}

Parser::Status Parser::init_element(std::vector<InitElement>& out) {
  if (!at_lparen()) return std::unexpected(error_here("expected an initial-state element"));
  const Location where = peek().where;
  const std::string head = peek(1).kind == Token::Kind::kSymbol ? peek(1).text : "";
  if (head == "and") {
    if (auto l = lparen(""); !l) return std::unexpected(l.error());
    ++pos_;
    while (!at_rparen()) {
      if (auto s = init_element(out); !s) return s;
    }
    return rparen("closing 'and'");
  }
  if (head == "oneof" || head == "or" || head == "invariant" || head == "at-least-one" ||
      head == "exactly-one" || head == "at-most-one") {
    return init_group(head, where, out);
  }
  if (head == "unknown") {
    if (auto l = lparen(""); !l) return std::unexpected(l.error());
    ++pos_;
    auto a = atom("in 'unknown'");
    if (!a) return std::unexpected(a.error());
    const Location aw = a->where;
    out.push_back(
        InitElement{InitElement::Kind::kUnknown, {Literal{std::move(*a), true, aw}}, where});
    return rparen("closing 'unknown' (it takes one atom)");
  }
  if (head == "forall" || head == "when" || head == "imply") {
    return std::unexpected(
        error_at(peek(1).where, fmt::format("'{}' is not supported in :init", head)));
  }
  auto l = literal("in :init");
  if (!l) return std::unexpected(l.error());
  out.push_back(InitElement{InitElement::Kind::kLiteral, {std::move(*l)}, where});
  return {};
}

// A group of literals in :init. CLG: `oneof` (exactly one holds), `or` (at least one).
// GPT / K-replanner / PO-PRP: `invariant` and `at-least-one` are `or`; `exactly-one` is
// `oneof`; `at-most-one` is the binary clauses (or (not li) (not lj)) for i < j (the
// translation turns an `or` whose literals are pairwise exclusive that way into a Kx set,
// exactly as a `oneof`).
Parser::Status Parser::init_group(const std::string& head, Location where,
                                  std::vector<InitElement>& out) {
  if (auto l = lparen(""); !l) return std::unexpected(l.error());
  ++pos_;
  const bool exactly_one = head == "oneof" || head == "exactly-one";
  InitElement e{exactly_one ? InitElement::Kind::kOneOf : InitElement::Kind::kOr, {}, where};
  const std::string context =
      fmt::format("in '{}' (opened at {}:{})", head, where.line, where.column);
  while (!at_rparen()) {
    auto l = literal(context.c_str());
    if (!l) return std::unexpected(l.error());
    e.literals.push_back(std::move(*l));
  }
  if (e.literals.empty()) return std::unexpected(error_at(where, fmt::format("empty '{}'", head)));
  if (head == "at-most-one") {
    for (std::size_t i = 0; i < e.literals.size(); ++i) {
      for (std::size_t j = i + 1; j < e.literals.size(); ++j) {
        Literal a = e.literals[i], b = e.literals[j];
        a.positive = !a.positive;
        b.positive = !b.positive;
        out.push_back(InitElement{InitElement::Kind::kOr, {std::move(a), std::move(b)}, where});
      }
    }
  } else {
    out.push_back(std::move(e));
  }
  return rparen("");
}

std::expected<Problem, Error> Parser::problem() {
  Problem p;
  p.file = file_;
  auto where = lparen("at the start of the problem");
  if (!where) return std::unexpected(where.error());
  p.where = *where;
  if (auto k = keyword("define"); !k) return std::unexpected(k.error());
  if (auto l = lparen("before 'problem'"); !l) return std::unexpected(l.error());
  if (auto k = keyword("problem"); !k) return std::unexpected(k.error());
  auto name = symbol("the problem name");
  if (!name) return std::unexpected(name.error());
  p.name = name->text;
  if (auto r = rparen("after the problem name"); !r) return std::unexpected(r.error());
  bool have_goal = false;
  while (!at_rparen()) {
    auto section = lparen("opening a problem section");
    if (!section) return std::unexpected(section.error());
    auto key = symbol("a section keyword");
    if (!key) return std::unexpected(key.error());
    const std::string& k = key->text;
    if (k == ":domain") {
      auto d = symbol("the domain name");
      if (!d) return std::unexpected(d.error());
      p.domain_name = d->text;
      p.domain_where = d->where;
    } else if (k == ":requirements") {
      while (at_symbol()) ++pos_;
    } else if (k == ":objects") {
      auto list = typed_list("an object name");
      if (!list) return std::unexpected(list.error());
      p.objects.insert(p.objects.end(), list->begin(), list->end());
    } else if (k == ":init") {
      while (!at_rparen()) {
        if (auto s = init_element(p.init); !s) return std::unexpected(s.error());
      }
    } else if (k == ":goal") {
      auto g = formula();
      if (!g) return std::unexpected(g.error());
      p.goal = std::move(*g);
      have_goal = true;
    } else if (k == ":hidden") {
      while (!at_rparen()) {
        auto l = literal("in :hidden");
        if (!l) return std::unexpected(l.error());
        p.hidden.push_back(std::move(*l));
      }
    } else {
      return std::unexpected(error_at(
          key->where,
          fmt::format("unsupported problem section '{}' (see knowledge/pddl/README.md)", k)));
    }
    if (auto r = rparen("closing the section"); !r) return std::unexpected(r.error());
  }
  if (auto r = rparen("closing the problem"); !r) return std::unexpected(r.error());
  if (peek().kind != Token::Kind::kEnd) {
    return std::unexpected(error_here("expected end of file after the problem"));
  }
  if (!have_goal) return std::unexpected(error_at(p.where, "the problem has no :goal"));
  return p;
}

}  // namespace

std::expected<Domain, Error> parse_domain(std::string_view text, const std::string& file) {
  auto tokens = tokenize(text, file);
  if (!tokens) return std::unexpected(tokens.error());
  return Parser(std::move(*tokens), file).domain();
}

std::expected<Problem, Error> parse_problem(std::string_view text, const std::string& file) {
  auto tokens = tokenize(text, file);
  if (!tokens) return std::unexpected(tokens.error());
  return Parser(std::move(*tokens), file).problem();
}

}  // namespace kvp::pddl
