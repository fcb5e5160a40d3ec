#include "knowledge/tie_ranks.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <string>
#include <unordered_set>

namespace kvp::knowledge {

namespace {

uint64_t mix(uint64_t h, uint64_t v) {
  // splitmix64 step over the running hash: order-sensitive, well spread.
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h += 0x9e3779b97f4a7c15ull;
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

uint64_t hash_text(const std::string& s) { return std::hash<std::string>{}(s); }

size_t distinct(const std::vector<uint64_t>& a, const std::vector<uint64_t>& b) {
  std::unordered_set<uint64_t> s(a.begin(), a.end());
  for (uint64_t x : b) s.insert(mix(x, 0x5eed));
  return s.size();
}

// Rank by (colour, id): a permutation of 0..n-1.
std::vector<int> ranks_of(const std::vector<uint64_t>& colour) {
  std::vector<int> order(colour.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return colour[a] < colour[b]; });
  std::vector<int> rank(colour.size());
  for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  return rank;
}

}  // namespace

TieRanks structural_ranks(const RelaxedTask& r, const KnowledgeState& init, int max_rounds) {
  const Task& task = r.task();
  const auto& ops = r.ops();
  const int nf = r.num_facts();
  const int no = static_cast<int>(ops.size());
  std::vector<uint64_t> fc(nf, 1), oc(no, 2);
  // Initial colours: what holds initially, what the goal asks, the domain's names.
  std::vector<int> init_facts;
  r.initial_facts(init, init_facts);
  for (int f : init_facts) fc[f] = mix(fc[f], 11);
  for (int g : r.goal_facts())
    if (g >= 0) fc[g] = mix(fc[g], 13);
  for (int g : r.goal_forall_facts()) fc[g] = mix(fc[g], 17);
  for (AtomId a = 0; a < task.num_atoms(); ++a) {
    uint64_t p = hash_text(task.atoms()[a].predicate);
    for (int k = 0; k < 3; ++k) fc[3 * a + k] = mix(mix(fc[3 * a + k], p), 100 + k);
  }
  for (TermId t = 0; t < task.num_terms(); ++t) {
    uint64_t fn = hash_text(task.terms()[t].function);
    for (auto [v, f] : r.values_of(t)) fc[f] = mix(mix(fc[f], fn), 200);
  }
  for (int o = 0; o < no; ++o) {
    const auto& op = ops[o];
    uint64_t c = mix(oc[o], static_cast<uint64_t>(op.cost));
    if (op.action >= 0) c = mix(c, hash_text(task.actions()[op.action].name));
    c = mix(c, op.branch >= 0 ? 7 : (op.action >= 0 ? 5 : 3));
    oc[o] = mix(mix(c, op.pre.size()), op.add.size());
  }
  TieRanks out;
  size_t classes = distinct(fc, oc);
  std::vector<uint64_t> buf;
  for (int round = 0; round < max_rounds; ++round) {
    std::vector<uint64_t> nfc(nf), noc(no);
    for (int f = 0; f < nf; ++f) {
      buf.clear();
      for (int o : r.pre_of()[f]) buf.push_back(mix(oc[o], 1));
      for (int o : r.achievers()[f]) buf.push_back(mix(oc[o], 2));
      std::sort(buf.begin(), buf.end());
      uint64_t h = fc[f];
      for (uint64_t x : buf) h = mix(h, x);
      nfc[f] = h;
    }
    for (int o = 0; o < no; ++o) {
      buf.clear();
      for (int p : ops[o].pre) buf.push_back(mix(fc[p], 1));
      for (int a : ops[o].add) buf.push_back(mix(fc[a], 2));
      std::sort(buf.begin(), buf.end());
      uint64_t h = oc[o];
      for (uint64_t x : buf) h = mix(h, x);
      noc[o] = h;
    }
    fc.swap(nfc);
    oc.swap(noc);
    out.rounds = round + 1;
    size_t now = distinct(fc, oc);
    if (now == classes) break;
    classes = now;
  }
  out.colours = static_cast<int>(classes);
  out.fact = ranks_of(fc);
  out.op = ranks_of(oc);
  // An action's colour: its unconditional operator's (or, pruned from the relaxation, its
  // schema's name); atoms by their KT fact.
  std::vector<uint64_t> ac(task.actions().size());
  for (size_t a = 0; a < ac.size(); ++a) ac[a] = mix(hash_text(task.actions()[a].name), 99);
  for (int o = 0; o < no; ++o)
    if (ops[o].action >= 0) ac[ops[o].action] = mix(ac[ops[o].action], oc[o]);
  out.action = ranks_of(ac);
  std::vector<uint64_t> atc(task.num_atoms());
  for (AtomId a = 0; a < task.num_atoms(); ++a) atc[a] = fc[3 * a];
  out.atom = ranks_of(atc);
  return out;
}

}  // namespace kvp::knowledge
