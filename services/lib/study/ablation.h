// `bionic study --ablation`: which reading of the paper causes which difference. From a base
// configuration (the --paper set at a chosen number of maps) one switch is changed at a time,
// plus the combination judged most faithful; each variant is a study of its own in
// OUT/<variant>/ (resumable like every study), and OUT/claims.md says, for every claim of the
// paper's Results, whether each variant reproduces it and with which figure.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "study/study_report.h"
#include "study/study_runner.h"

namespace bionic::study {

struct AblationVariant {
  std::string name;    // folder name, e.g. "field-product"
  std::string change;  // what differs from the base, e.g. "--field-generator product"
  std::function<void(StudyConfig*)> apply;
  // Whether the change can alter a run of this configuration; runs it cannot alter are copied
  // from the base variant's folder instead of being run again.
  std::function<bool(const RunSpec&)> affects;
};

// Which readings an ablation varies.
enum class AblationSet {
  // The readings of the fields, CA, the spiral, time and kriging, from every reading at its
  // first default (StudyConfig::PaperFirstReadings).
  kReadings,
  // The team's readings (current-goal weight, start, PtP's route) and the fields' roughness,
  // from --paper's other readings with the paper's team readings (StudyConfig::PaperTeamBase).
  kTeam,
};
StatusOr<AblationSet> ParseAblationSet(const std::string& name);  // "readings" or "team"
// The configuration a set's variants change.
StudyConfig AblationBase(AblationSet set);

// The variants, the base first ("base": `base` unchanged).
std::vector<AblationVariant> AblationVariants(AblationSet set = AblationSet::kReadings);

// The configuration of one variant: `base` with the change applied, in OUT/<name>.
StudyConfig VariantConfig(const StudyConfig& base, const AblationVariant& variant);

struct ClaimCell {
  bool reproduced = false;
  bool known = false;  // false: the runs it needs are missing
  std::string figure;  // the figure that decides it
};

struct Claim {
  std::string id;         // "C1"
  std::string statement;  // the paper's claim, short
  std::string source;     // where in the paper
  std::function<ClaimCell(const StudyResults&)> evaluate;
};

// The claims of the paper's Results section that a study can check.
std::vector<Claim> PaperClaims();

// Runs every variant (what is missing of it) and writes each variant's report and
// OUT/claims.md. `progress` receives each variant's name and progress.
Status RunAblation(const StudyConfig& base, AblationSet set, bool report_only,
                   const std::function<void(const std::string&, const StudyProgress&)>& progress);

// The claims (rows) against the studies (columns, named `names`): ✓, ✗ or ? and the figure that
// decides each, and a last row counting the ✓.
std::string ClaimsTable(const std::vector<std::string>& names,
                        const std::vector<StudyResults>& results);

// claims.md from the variants' results (in AblationVariants() order).
std::string ClaimsMarkdown(const std::vector<std::string>& variant_names,
                           const std::vector<std::string>& changes,
                           const std::vector<StudyResults>& results);

}  // namespace bionic::study
