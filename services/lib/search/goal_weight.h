// How SBS's current-goal weight follows the size of the team, in the study and in the live
// planner (which keys it by the number of active agents).
//
// The paper uses weight_prefer_current_goal = 10 for one or two agents and 1 for four or more
// because those "performed best" in its code. The weight that performs best here was found by
// a sweep in this code (`bionic study --goal-weight-sweep`, docs/study.md), for the start rule
// `--paper` uses; that per-N table is the default ("tuned").
//
//   StatusOr<GoalWeightRule> rule = GoalWeightRule::Parse("fixed:10");
//   SbsWeights w = rule->Weights(/*agents=*/4);  // the paper's other weights, goal weight 10
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "search/score.h"

namespace bionic::search {

struct GoalWeightRule {
  enum class Kind {
    kTuned,  // the sweep's per-N table (TunedGoalWeights)
    kPaper,  // 10 for one or two agents, 1 for four or more
    kFixed,  // `fixed` at every team size
    kTable,  // `table`
  };
  Kind kind = Kind::kTuned;
  double fixed = 10.0;
  // kTable: (smallest team size, weight) pairs in ascending team size; a team of N takes the
  // weight of the last entry whose size is ≤ N (the first entry below its size).
  std::vector<std::pair<int, double>> table;

  // "tuned", "paper", "fixed:W" or "table:N=W,N=W,…" (e.g. "table:1=10,4=3,16=1").
  static StatusOr<GoalWeightRule> Parse(const std::string& name);
  std::string Name() const;  // the inverse of Parse
  // The current-goal weight for a team of `agents` (≥ 1).
  double For(int agents) const;
  // The paper's weights (SbsWeights' defaults) with For(agents) as the current-goal weight.
  SbsWeights Weights(int agents) const;

  bool operator==(const GoalWeightRule& o) const {
    return kind == o.kind && fixed == o.fixed && table == o.table;
  }
  bool operator!=(const GoalWeightRule& o) const { return !(*this == o); }
};

// The sweep's table, as GoalWeightRule::table: the weight with the best overall score for each
// team size of the sweep (docs/study.md has the sweep's figures).
const std::vector<std::pair<int, double>>& TunedGoalWeights();

}  // namespace bionic::search
