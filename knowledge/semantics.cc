#include "knowledge/semantics.h"

namespace kvp::knowledge {

bool holds(const Task& task, const Condition& c, const KnowledgeState& s, ExternEvaluator* ext) {
  switch (c.kind) {
    case CondKind::kK:
      return s.kf(c.id) == Truth::kTrue;
    case CondKind::kKNot:
      return s.kf(c.id) == Truth::kFalse;
    case CondKind::kNotK:
      return s.kf(c.id) != Truth::kTrue;
    case CondKind::kNotKNot:
      return s.kf(c.id) != Truth::kFalse;
    case CondKind::kKw:
      return s.kf(c.id) != Truth::kUnknown || s.kw(c.id);
    case CondKind::kNotKw:
      return s.kf(c.id) == Truth::kUnknown && !s.kw(c.id);
    case CondKind::kKEq:
    case CondKind::kNotKEq: {
      bool eq = s.value(c.id) == c.value;
      if (!eq && c.value >= 0) {
        const auto& rt = task.objects()[c.value].runtime_of;
        if (rt && *rt == c.id) eq = s.value(c.id) != kNoObject || s.kv(c.id);
      }
      return c.kind == CondKind::kKEq ? eq : !eq;
    }
    case CondKind::kKv:
      return s.value(c.id) != kNoObject || s.kv(c.id);
    case CondKind::kNotKv:
      return s.value(c.id) == kNoObject && !s.kv(c.id);
    case CondKind::kExtern:
    case CondKind::kExternStar:
      return ext != nullptr && ext->holds(c.id, s);
    case CondKind::kFalse:
      return false;
  }
  return false;
}

bool holds_all(const Task& task, const std::vector<Condition>& cs, const KnowledgeState& s,
               ExternEvaluator* ext) {
  for (const Condition& c : cs)
    if (!holds(task, c, s, ext)) return false;
  return true;
}

bool holds(const Task& task, const Implication& i, const KnowledgeState& s, ExternEvaluator* ext) {
  return !holds_all(task, i.antecedent, s, ext) || holds_all(task, i.consequent, s, ext);
}

bool goal_holds(const Task& task, const KnowledgeState& s, ExternEvaluator* ext) {
  if (!holds_all(task, task.goal(), s, ext)) return false;
  for (const Implication& i : task.goal_foralls())
    if (!holds(task, i, s, ext)) return false;
  return true;
}

std::optional<std::string> why_not_applicable(const Task& task, ActionId a, const KnowledgeState& s,
                                              ExternEvaluator* ext) {
  const GroundAction& g = task.actions()[a];
  for (const Condition& c : g.pre)
    if (!holds(task, c, s, ext)) return task.condition_name(c) + " does not hold";
  for (const Implication& i : g.foralls) {
    if (holds_all(task, i.antecedent, s, ext)) {
      for (const Condition& c : i.consequent)
        if (!holds(task, c, s, ext)) {
          std::string ante;
          for (const Condition& x : i.antecedent)
            ante += (ante.empty() ? "" : " & ") + task.condition_name(x);
          return "forallK instance " + ante + " => " + task.condition_name(c) + " does not hold";
        }
    }
  }
  return std::nullopt;
}

bool applicable(const Task& task, ActionId a, const KnowledgeState& s, ExternEvaluator* ext) {
  const GroundAction& g = task.actions()[a];
  if (!holds_all(task, g.pre, s, ext)) return false;
  for (const Implication& i : g.foralls)
    if (!holds(task, i, s, ext)) return false;
  return true;
}

namespace {

void retire_atom(const Task& task, KnowledgeState& s, AtomId a) {
  s.set_kw(a, false);
  for (int k : task.kx_of_atom()[a]) s.set_kx_active(k, false);
}

void apply_effect(const Task& task, KnowledgeState& s, const KnowledgeState& old, const Effect& e,
                  bool deletes) {
  switch (e.kind) {
    case EffectKind::kDelKf:
      if (deletes) {
        if (old.kf(e.id) == Truth::kTrue) s.set_kf(e.id, Truth::kUnknown);
        retire_atom(task, s, e.id);
      }
      break;
    case EffectKind::kDelKfNot:
      if (deletes) {
        if (old.kf(e.id) == Truth::kFalse) s.set_kf(e.id, Truth::kUnknown);
        retire_atom(task, s, e.id);
      }
      break;
    case EffectKind::kDelValue:
      if (deletes) {
        if (old.value(e.id) == e.value) s.set_value(e.id, kNoObject);
        s.set_kv(e.id, false);
      }
      break;
    case EffectKind::kDelKw:
      if (deletes) s.set_kw(e.id, false);
      break;
    case EffectKind::kDelKv:
      if (deletes) s.set_kv(e.id, false);
      break;
    case EffectKind::kAddKf:
      if (!deletes) {
        s.set_kf(e.id, Truth::kTrue);
        retire_atom(task, s, e.id);
      }
      break;
    case EffectKind::kAddKfNot:
      if (!deletes) {
        s.set_kf(e.id, Truth::kFalse);
        retire_atom(task, s, e.id);
      }
      break;
    case EffectKind::kSetValue:
      if (!deletes) {
        s.set_value(e.id, e.value);
        s.set_kv(e.id, false);
      }
      break;
    case EffectKind::kAddKw:
    case EffectKind::kAddKv:
      break;  // applied last, see apply()
  }
}

}  // namespace

KnowledgeState apply(const Task& task, ActionId a, const KnowledgeState& s, ExternEvaluator* ext) {
  const GroundAction& g = task.actions()[a];
  std::vector<const std::vector<Effect>*> lists{&g.effects};
  for (const ConditionalEffect& ce : g.conditional)
    if (holds_all(task, ce.condition, s, ext)) lists.push_back(&ce.effects);
  KnowledgeState out = s;
  for (bool deletes : {true, false})
    for (const auto* l : lists)
      for (const Effect& e : *l) apply_effect(task, out, s, e, deletes);
  // Sensing effects last, so a Kf change by the same action does not retire them.
  for (const auto* l : lists)
    for (const Effect& e : *l) {
      if (e.kind == EffectKind::kAddKw && out.kf(e.id) == Truth::kUnknown) out.set_kw(e.id, true);
      if (e.kind == EffectKind::kAddKv && out.value(e.id) == kNoObject) out.set_kv(e.id, true);
    }
  apply_kx_inference(task, out);
  return out;
}

bool can_branch(const KnowledgeState& s, AtomId p) { return s.kf(p) == Truth::kUnknown && s.kw(p); }

std::optional<KnowledgeState> branch(const Task& task, const KnowledgeState& s, AtomId p,
                                     bool value) {
  KnowledgeState out = s;
  out.set_kf(p, value ? Truth::kTrue : Truth::kFalse);
  out.set_kw(p, false);
  if (!apply_kx_inference(task, out)) return std::nullopt;
  return out;
}

bool apply_kx_inference(const Task& task, KnowledgeState& s) {
  const auto& sets = task.kx_sets();
  bool ok = true;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int i = 0; i < static_cast<int>(sets.size()); ++i) {
      if (!s.kx_active(i)) continue;
      int n_true = 0, n_unknown = 0;
      const std::pair<AtomId, bool>* last_unknown = nullptr;
      for (const auto& lit : sets[i].literals) {
        Truth t = s.kf(lit.first);
        if (t == Truth::kUnknown) {
          ++n_unknown;
          last_unknown = &lit;
        } else if ((t == Truth::kTrue) == lit.second) {
          ++n_true;
        }
      }
      if (n_true > 1 || (n_true == 0 && n_unknown == 0)) {
        ok = false;
        s.set_kx_active(i, false);
        continue;
      }
      if (n_true == 1) {
        for (const auto& lit : sets[i].literals)
          if (s.kf(lit.first) == Truth::kUnknown) {
            s.set_kf(lit.first, lit.second ? Truth::kFalse : Truth::kTrue);
            s.set_kw(lit.first, false);
          }
        s.set_kx_active(i, false);
        changed = true;
      } else if (n_unknown == 1) {
        s.set_kf(last_unknown->first, last_unknown->second ? Truth::kTrue : Truth::kFalse);
        s.set_kw(last_unknown->first, false);
        s.set_kx_active(i, false);
        changed = true;
      }
    }
  }
  return ok;
}

}  // namespace kvp::knowledge
