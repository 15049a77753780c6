#include "search/goal_weight.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bionic::search {
namespace {

bool ParseWeight(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(*value) && *value >= 0.0;
}

double Lookup(const std::vector<std::pair<int, double>>& table, int agents) {
  double weight = table.front().second;
  for (const auto& [size, w] : table) {
    if (size <= agents) weight = w;
  }
  return weight;
}

}  // namespace

const std::vector<std::pair<int, double>>& TunedGoalWeights() {
  // `bionic study --goal-weight-sweep 0.3,1,3,10,30,100 --agents 1,2,4,8,16 --maps 20 --seed 3
  // --start spread` with --paper's readings of the fields, CA and spiral (docs/study.md). Each
  // size's own best lies within a few percent of weight 3's, and those per-size picks, taken as
  // a table, made neighbouring sizes differ by their noise (Table 3 then rejected "N/2 beats N"
  // where the paper does not); weight 3 has the lowest mean score over the five sizes, so it is
  // the weight of every size. Seed 3, so that the study's own maps (seed 1) test the table
  // rather than tune it.
  static const std::vector<std::pair<int, double>> table = {
      {1, 3.0}, {2, 3.0}, {4, 3.0}, {8, 3.0}, {16, 3.0}};
  return table;
}

StatusOr<GoalWeightRule> GoalWeightRule::Parse(const std::string& name) {
  GoalWeightRule rule;
  const Status bad = Status::InvalidArgument(
      "goal weight must be tuned, paper, fixed:W or table:N=W,N=W,… (W ≥ 0, N ≥ 1 rising), not '" +
      name + "'");
  if (name == "tuned") return rule;
  if (name == "paper") {
    rule.kind = Kind::kPaper;
    return rule;
  }
  if (name.rfind("fixed:", 0) == 0) {
    rule.kind = Kind::kFixed;
    if (!ParseWeight(name.substr(6), &rule.fixed)) return bad;
    return rule;
  }
  if (name.rfind("table:", 0) == 0) {
    rule.kind = Kind::kTable;
    std::istringstream items(name.substr(6));
    std::string item;
    while (std::getline(items, item, ',')) {
      const size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0) return bad;
      const std::string size_text = item.substr(0, eq);
      if (size_text.find_first_not_of("0123456789") != std::string::npos || size_text.size() > 6)
        return bad;
      const int size = std::atoi(size_text.c_str());
      double weight = 0.0;
      if (size < 1 || !ParseWeight(item.substr(eq + 1), &weight)) return bad;
      if (!rule.table.empty() && size <= rule.table.back().first) return bad;
      rule.table.emplace_back(size, weight);
    }
    if (rule.table.empty()) return bad;
    return rule;
  }
  return bad;
}

std::string GoalWeightRule::Name() const {
  std::ostringstream s;
  switch (kind) {
    case Kind::kTuned:
      return "tuned";
    case Kind::kPaper:
      return "paper";
    case Kind::kFixed:
      s << "fixed:" << fixed;
      return s.str();
    case Kind::kTable:
      s << "table:";
      for (size_t i = 0; i < table.size(); ++i) {
        s << (i ? "," : "") << table[i].first << "=" << table[i].second;
      }
      return s.str();
  }
  return "tuned";
}

double GoalWeightRule::For(int agents) const {
  switch (kind) {
    case Kind::kTuned:
      return Lookup(TunedGoalWeights(), agents);
    case Kind::kPaper:
      return SbsWeights::PaperDefaults(agents).prefer_current_goal;
    case Kind::kFixed:
      return fixed;
    case Kind::kTable:
      return table.empty() ? SbsWeights{}.prefer_current_goal : Lookup(table, agents);
  }
  return SbsWeights{}.prefer_current_goal;
}

SbsWeights GoalWeightRule::Weights(int agents) const {
  SbsWeights w;
  w.prefer_current_goal = For(agents);
  return w;
}

}  // namespace bionic::search
