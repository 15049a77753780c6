// `bionic study --goal-weight-sweep W,W,…`: which current-goal weight suits each team size.
// Every SBS team size of the study runs with each weight (the paper's other weights, no
// obstacles, the study's start rule and maps); the sweep writes, per team size and weight, the
// mean and bootstrap 95 % interval of SSE, CA90 and CA99 at each milestone, and the best weight
// of each team size, into OUT/goal_weight_sweep.csv and OUT/goal_weight_sweep.md.
//
// The best weight has the lowest overall score: the mean over the milestones of its mean SSE
// divided by the lowest mean SSE any weight reached at that milestone (1 is best everywhere).
// Each milestone counts alike, so the early budget, where SSE is several times larger, does not
// outweigh the end, and the late map, where the paper's claims are tested, does not hide the
// burn-in.
#pragma once

#include <string>
#include <vector>

#include "study/study_report.h"

namespace bionic::study {

// SBS at each of `agents` × each of `weights`, without obstacles.
std::vector<RunSpec> GoalWeightSweepRuns(const std::vector<double>& weights,
                                         const std::vector<int>& agents);

struct SweepChoice {
  int agents = 0;
  double best_weight = 0.0;
  double best_score = 0.0;
};

// Writes the sweep's tables from a study of GoalWeightSweepRuns and returns each team size's
// best weight (team sizes in rising order). Configurations that are not SBS without obstacles
// are ignored.
StatusOr<std::vector<SweepChoice>> WriteGoalWeightSweep(const StudyResults& results);

// "table:1=10,2=10,…": the choices as a --goal-weight rule.
std::string SweepRuleName(const std::vector<SweepChoice>& choices);

}  // namespace bionic::study
