#pragma once
/// @file
/// Structural tie-break ranks for the search: an order of the relaxed facts, the relaxed
/// operators and the ground actions that depends only on the task's structure (which facts
/// each operator needs and gives, which hold initially, which are goals, schema and predicate
/// names of the domain), never on object names or on the order of the problem's lines.
/// Computed by colour refinement (1-dimensional Weisfeiler-Leman) over the bipartite graph of
/// facts and operators; items of one final colour keep their id order (for items swapped by a
/// symmetry of the task that order is as good as any). With these ranks the FF heuristic
/// breaks h_add ties and orders helpful actions, and the search orders successors, the same way
/// for a problem and any renaming of its objects.
///
/// Not thread safe to share while being built; immutable and freely shared afterwards.

#include <vector>

#include "knowledge/relaxation.h"
#include "knowledge/state.h"

namespace kvp::knowledge {

struct TieRanks {
  std::vector<int> fact;    ///< rank of each relaxed fact (a permutation of 0..facts-1)
  std::vector<int> op;      ///< rank of each relaxed operator
  std::vector<int> action;  ///< rank of each ground action (a permutation)
  std::vector<int> atom;    ///< rank of each atom (a permutation)
  int rounds = 0;           ///< refinement rounds run
  int colours = 0;          ///< distinct final colours over facts and operators
};

/// At most `max_rounds` refinement rounds (each O(edges log edges)); refinement also stops
/// when a round splits no colour class.
TieRanks structural_ranks(const RelaxedTask& relaxed, const KnowledgeState& init,
                          int max_rounds = 256);

}  // namespace kvp::knowledge
