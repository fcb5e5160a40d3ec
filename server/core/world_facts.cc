#include "server/core/world_facts.h"

#include <algorithm>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "knowledge/semantics.h"

namespace kvp::server::core {

namespace k = kvp::knowledge;

namespace {

struct Relation {
  std::map<std::pair<k::ObjectId, k::ObjectId>, k::AtomId> atoms;  // (object, location) -> atom
  std::map<k::ObjectId, k::TermId> terms;                          // object -> term
};

Relation index(const k::Task& task, const std::string& name) {
  Relation r;
  for (k::AtomId a = 0; a < task.num_atoms(); ++a) {
    const auto& atom = task.atoms()[a];
    if (atom.predicate == name && atom.args.size() == 2) r.atoms[{atom.args[0], atom.args[1]}] = a;
  }
  for (k::TermId t = 0; t < task.num_terms(); ++t) {
    const auto& term = task.terms()[t];
    if (term.function == name && term.args.size() == 1) r.terms[term.args[0]] = t;
  }
  return r;
}

std::string names(const k::Task& task, const std::vector<k::ObjectId>& ids) {
  std::string out;
  for (auto id : ids) out += (out.empty() ? "" : " or ") + task.object_name(id);
  return out;
}

}  // namespace

std::vector<WorldOverride> apply_seen(const k::Task& task, const std::string& relation,
                                      const std::vector<SeenObject>& seen, k::KnowledgeState& s) {
  std::vector<WorldOverride> changes;
  if (relation.empty() || seen.empty()) return changes;
  std::map<std::string, k::ObjectId> object_ids;
  for (k::ObjectId o = 0; o < static_cast<k::ObjectId>(task.objects().size()); ++o) {
    object_ids[task.objects()[o].name] = o;
  }
  const Relation rel = index(task, relation);
  for (const auto& obj : seen) {
    const auto o = object_ids.find(obj.object);
    if (o == object_ids.end() || obj.locations.empty()) continue;
    std::vector<k::ObjectId> at;
    for (const auto& l : obj.locations) {
      if (auto id = object_ids.find(l); id != object_ids.end()) at.push_back(id->second);
    }
    if (at.empty()) continue;
    const auto seen_at = [&](k::ObjectId l) {
      return std::find(at.begin(), at.end(), l) != at.end();
    };

    if (auto t = rel.terms.find(o->second); t != rel.terms.end()) {
      const k::ObjectId known = s.value(t->second);
      if (known == k::kNoObject || seen_at(known)) continue;
      s.set_value(t->second, at.size() == 1 ? at.front() : k::kNoObject);
      changes.push_back({task.term_name(t->second), task.object_name(known), names(task, at),
                         fmt::format("{} is at {}, not at {}", obj.object, names(task, at),
                                     task.object_name(known))});
      continue;
    }
    std::vector<k::ObjectId> known_true;
    for (const auto& [key, atom] : rel.atoms) {
      if (key.first == o->second && s.kf(atom) == k::Truth::kTrue) known_true.push_back(key.second);
    }
    if (known_true.empty() || std::any_of(known_true.begin(), known_true.end(), seen_at)) continue;
    for (auto l : known_true) s.set_kf(rel.atoms.at({o->second, l}), k::Truth::kFalse);
    if (at.size() == 1) {
      if (auto a = rel.atoms.find({o->second, at.front()}); a != rel.atoms.end()) {
        s.set_kf(a->second, k::Truth::kTrue);
      }
    }
    changes.push_back({fmt::format("{}({}, ?)", relation, obj.object), names(task, known_true),
                       names(task, at),
                       fmt::format("{} is at {}, not at {}", obj.object, names(task, at),
                                   names(task, known_true))});
  }
  if (!changes.empty()) k::apply_kx_inference(task, s);
  return changes;
}

namespace {
const char* truth_name(k::Truth t) {
  return t == k::Truth::kTrue ? "true" : t == k::Truth::kFalse ? "false" : "unknown";
}
}  // namespace

std::vector<WorldOverride> apply_held(const k::Task& task, const WorldRelations& relations,
                                      const std::vector<SeenObject>& seen, k::KnowledgeState& s) {
  std::vector<WorldOverride> changes;
  if (relations.held.empty() || seen.empty()) return changes;
  std::map<k::ObjectId, k::AtomId> held_atoms;  // object -> held(object)
  std::optional<k::AtomId> hand_empty;
  for (k::AtomId a = 0; a < task.num_atoms(); ++a) {
    const auto& atom = task.atoms()[a];
    if (atom.predicate == relations.held && atom.args.size() == 1) held_atoms[atom.args[0]] = a;
    if (atom.predicate == relations.hand_empty && atom.args.empty()) hand_empty = a;
  }
  std::map<std::string, k::ObjectId> object_ids;
  for (k::ObjectId o = 0; o < static_cast<k::ObjectId>(task.objects().size()); ++o) {
    object_ids[task.objects()[o].name] = o;
  }
  bool holds_any = false;
  bool released = false;
  for (const auto& obj : seen) {
    const auto o = object_ids.find(obj.object);
    if (o == object_ids.end()) continue;
    const auto atom = held_atoms.find(o->second);
    if (atom == held_atoms.end()) continue;
    const bool held =
        !obj.held_by.empty() && (relations.robot.empty() || obj.held_by == relations.robot);
    holds_any = holds_any || held;
    const k::Truth known = s.kf(atom->second);
    if (held && known != k::Truth::kTrue) {
      s.set_kf(atom->second, k::Truth::kTrue);
      changes.push_back({task.atom_name(atom->second), truth_name(known), "true",
                         fmt::format("{} is held by {}", obj.object, obj.held_by)});
    } else if (!held && obj.held_by.empty() && known == k::Truth::kTrue) {
      s.set_kf(atom->second, k::Truth::kFalse);
      changes.push_back({task.atom_name(atom->second), truth_name(known), "false",
                         fmt::format("{} is not held", obj.object)});
      released = true;
    }
  }
  if (hand_empty) {
    const k::Truth known = s.kf(*hand_empty);
    if (holds_any && known == k::Truth::kTrue) {
      s.set_kf(*hand_empty, k::Truth::kFalse);
      changes.push_back(
          {task.atom_name(*hand_empty), truth_name(known), "false", "the hand is not empty"});
    } else if (!holds_any && released && known != k::Truth::kTrue) {
      s.set_kf(*hand_empty, k::Truth::kTrue);
      changes.push_back(
          {task.atom_name(*hand_empty), truth_name(known), "true", "the hand is empty"});
    }
  }
  if (!changes.empty()) k::apply_kx_inference(task, s);
  return changes;
}

std::vector<WorldOverride> apply_world(const k::Task& task, const WorldRelations& relations,
                                       const std::vector<SeenObject>& seen, k::KnowledgeState& s) {
  auto changes = apply_seen(task, relations.object_at, seen, s);
  auto held = apply_held(task, relations, seen, s);
  changes.insert(changes.end(), held.begin(), held.end());
  return changes;
}

}  // namespace kvp::server::core
