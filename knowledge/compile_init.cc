// Compiler: fluent marking and loading the initial state and the static database.
#include "knowledge/compile_internal.h"

#include <fmt/format.h>

namespace kvp::knowledge::compile_internal {

// ---- fluents and the static database ---------------------------------------------------

void Compiler::mark_effect(const ast::Effect& e) {
  using K = ast::Effect::Kind;
  if (e.kind == K::kAdd || e.kind == K::kDel) {
    if (e.db == "Kv") {
      funcs_[e.lit.atom.name].fluent = true;
      if (e.kind == K::kAdd) funcs_[e.lit.atom.name].kv_capable = true;
    } else if (e.lit.value) {
      funcs_[e.lit.atom.name].fluent = true;
    } else {
      preds_[e.lit.atom.name].fluent = true;
    }
  }
  for (const auto& x : e.body) mark_effect(x);
}

void Compiler::mark_fluents(const ast::Problem& p) {
  for (const auto& a : d_.actions)
    for (const auto& e : a.effects) mark_effect(e);
  for (const auto& it : p.init) {
    if (it.kind == ast::InitItem::Kind::kKw || it.kind == ast::InitItem::Kind::kKx)
      for (const auto& l : it.lits) preds_[l.atom.name].fluent = true;
    if (it.kind == ast::InitItem::Kind::kKv) {
      funcs_[it.term.name].fluent = true;
      funcs_[it.term.name].kv_capable = true;
    }
  }
}

std::vector<ObjectId> Compiler::const_args(const ast::Term& t) const {
  std::vector<ObjectId> out;
  for (const auto& a : t.args) out.push_back(*b_.find_object(a.name));
  return out;
}

TermId Compiler::init_term(const ast::Term& t) {
  return b_.term(t.name, const_args(t), funcs_.at(t.name).value);
}

void Compiler::load_init(const ast::Problem& p) {
  std::map<AtomId, bool> fluent_atoms;
  std::map<TermId, ObjectId> fluent_values;
  using K = ast::InitItem::Kind;
  for (const auto& it : p.init) {
    if (it.kind == K::kK) {
      const ast::Literal& l = it.lits[0];
      auto args = const_args(l.atom);
      if (l.value) {
        ObjectId v = *b_.find_object(l.value->name);
        auto& fi = funcs_.at(l.atom.name);
        ObjectId old = kNoObject;
        if (fi.fluent) {
          TermId t = b_.term(l.atom.name, args, fi.value);
          auto [pos, fresh] = fluent_values.emplace(t, v);
          if (fresh)
            b_.init_value(t, v);
          else
            old = pos->second;
        } else {
          auto [pos, fresh] = static_value_[l.atom.name].emplace(args, v);
          if (!fresh) old = pos->second;
        }
        if (old != kNoObject && old != v)
          fail(l.loc, fmt::format("'{}' is given two values", l.atom.name));
      } else {
        bool value = !l.negated;
        bool conflict = false;
        if (preds_.at(l.atom.name).fluent) {
          AtomId a = b_.atom(l.atom.name, args);
          auto [pos, fresh] = fluent_atoms.emplace(a, value);
          if (fresh)
            b_.init_atom(a, value);
          else
            conflict = pos->second != value;
        } else {
          auto& mine = value ? static_true_[l.atom.name] : static_false_[l.atom.name];
          auto& other = value ? static_false_[l.atom.name] : static_true_[l.atom.name];
          if (other.count(args)) conflict = true;
          mine.insert(args);
        }
        if (conflict)
          fail(l.loc, fmt::format("'{}' is initially known both true and false", l.atom.name));
      }
    } else if (it.kind == K::kKw) {
      b_.init_kw(b_.atom(it.lits[0].atom.name, const_args(it.lits[0].atom)));
    } else if (it.kind == K::kKv) {
      b_.init_kv(init_term(it.term));
    } else {
      KxSet set;
      for (const auto& l : it.lits)
        set.literals.push_back({b_.atom(l.atom.name, const_args(l.atom)), !l.negated});
      b_.add_kx(std::move(set));
    }
  }
}

}  // namespace kvp::knowledge::compile_internal
