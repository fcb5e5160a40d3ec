#include "knowledge/pddl/initial_states.h"

#include <unordered_map>

namespace kvp::pddl {

InitialStates::InitialStates(const GroundTask& task) : task_(task) {
  fixed_.assign(task.num_atoms(), false);
  for (int a : task.init_true) fixed_[static_cast<std::size_t>(a)] = true;
  std::unordered_map<int, int> var_of;
  for (int a : task.unknown) {
    var_of.emplace(a, static_cast<int>(vars_.size()));
    vars_.push_back(a);
  }
  watch_.resize(vars_.size());
  auto add = [&](const std::vector<GroundLiteral>& lits, bool exactly_one) {
    Constraint c;
    c.exactly_one = exactly_one;
    for (const GroundLiteral& l : lits) {
      auto it = var_of.find(l.atom);
      Entry e;
      e.positive = l.positive;
      if (it == var_of.end()) {
        e.fixed_value = fixed_[static_cast<std::size_t>(l.atom)] == l.positive;
      } else {
        e.var = it->second;
      }
      c.entries.push_back(e);
    }
    const int index = static_cast<int>(constraints_.size());
    for (const Entry& e : c.entries) {
      if (e.var >= 0 && (watch_[e.var].empty() || watch_[e.var].back() != index)) {
        watch_[e.var].push_back(index);
      }
    }
    constraints_.push_back(std::move(c));
  };
  for (const auto& o : task.oneof) add(o, true);
  for (const auto& c : task.clauses) add(c, false);
}

// Depth-first search with unit propagation; `values_` holds -1 (unassigned), 0 or 1 per
// variable and `trail_` the assignment order for undoing.
class InitialStates::Search {
 public:
  Search(const InitialStates& owner, std::mt19937_64* rng)
      : o_(owner),
        rng_(rng),
        values_(owner.vars_.size(), -1),
        queued_(owner.constraints_.size(), 0) {}

  // Runs the search; `emit` returns false to stop.
  void run(const std::function<bool(const State&)>& emit) {
    emit_ = &emit;
    for (std::size_t c = 0; c < o_.constraints_.size(); ++c) enqueue(static_cast<int>(c));
    if (!propagate()) return;
    descend();
  }

 private:
  int literal_value(const Entry& e) const {
    if (e.var < 0) return e.fixed_value ? 1 : 0;
    const int v = values_[e.var];
    return v < 0 ? -1 : ((v == 1) == e.positive ? 1 : 0);
  }
  void assign(int var, bool value) {
    values_[var] = value ? 1 : 0;
    trail_.push_back(var);
    for (int c : o_.watch_[var]) enqueue(c);
  }
  // A constraint waits in the queue at most once: forcing many literals of one long oneof
  // must not rescan it once per literal.
  void enqueue(int c) {
    if (queued_[static_cast<std::size_t>(c)]) return;
    queued_[static_cast<std::size_t>(c)] = 1;
    queue_.push_back(c);
  }
  void undo(std::size_t to) {
    while (trail_.size() > to) {
      values_[trail_.back()] = -1;
      trail_.pop_back();
    }
    for (int c : queue_) queued_[static_cast<std::size_t>(c)] = 0;
    queue_.clear();
  }
  // Makes literal `e` take truth value `truth` by assigning its variable.
  void force(const Entry& e, bool truth) { assign(e.var, truth == e.positive); }

  bool propagate() {
    while (!queue_.empty()) {
      const int index = queue_.back();
      queue_.pop_back();
      queued_[static_cast<std::size_t>(index)] = 0;
      const Constraint& c = o_.constraints_[static_cast<std::size_t>(index)];
      int n_true = 0;
      int n_open = 0;
      const Entry* open = nullptr;
      for (const Entry& e : c.entries) {
        const int v = literal_value(e);
        if (v == 1) ++n_true;
        if (v < 0) {
          ++n_open;
          open = &e;
        }
      }
      if (c.exactly_one && n_true > 1) return false;
      if (n_true == 0 && n_open == 0) return false;
      if (c.exactly_one && n_true == 1 && n_open > 0) {
        for (const Entry& e : c.entries) {
          if (literal_value(e) < 0) force(e, false);
        }
      } else if (n_true == 0 && n_open == 1) {
        force(*open, true);
      }
    }
    return true;
  }

  void descend() {
    while (next_ < values_.size() && values_[next_] >= 0) ++next_;
    if (next_ == values_.size()) {
      State s = o_.fixed_;
      for (std::size_t v = 0; v < values_.size(); ++v) {
        s[static_cast<std::size_t>(o_.vars_[v])] = values_[v] == 1;
      }
      if (!(*emit_)(s)) stopped_ = true;
      return;
    }
    const std::size_t var = next_;
    bool first = false;
    if (rng_ != nullptr) first = std::bernoulli_distribution(0.5)(*rng_);
    for (bool value : {first, !first}) {
      const std::size_t mark = trail_.size();
      assign(static_cast<int>(var), value);
      if (propagate()) descend();
      undo(mark);
      next_ = var;
      if (stopped_) return;
    }
  }

  const InitialStates& o_;
  std::mt19937_64* rng_;
  std::vector<int> values_;
  std::vector<int> trail_;
  std::vector<int> queue_;
  std::vector<char> queued_;
  std::size_t next_ = 0;
  bool stopped_ = false;
  const std::function<bool(const State&)>* emit_ = nullptr;
};

InitialStates::Outcome InitialStates::enumerate(
    std::size_t limit, const std::function<bool(const State&)>& visit) const {
  Outcome out;
  bool cut = false;
  if (limit == 0) return out;
  Search search(*this, nullptr);
  search.run([&](const State& s) {
    if (out.visited == limit) {  // one more exists beyond the limit
      cut = true;
      return false;
    }
    ++out.visited;
    if (!visit(s)) {
      cut = true;
      return false;
    }
    return true;
  });
  // Reaching the limit exactly leaves it open whether more exist: the extra state above tells.
  out.complete = !cut;
  return out;
}

std::optional<State> InitialStates::sample(std::mt19937_64& rng) const {
  std::optional<State> found;
  Search search(*this, &rng);
  search.run([&](const State& s) {
    found = s;
    return false;
  });
  return found;
}

std::size_t InitialStates::count(std::size_t limit) const {
  return enumerate(limit, [](const State&) { return true; }).visited;
}

}  // namespace kvp::pddl
