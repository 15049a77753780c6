// What a simulation study runs: which maps, which configurations, with which budget.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/status.h"
#include "study/simulation.h"

namespace bionic::study {

struct StudyConfig {
  int maps = 100;  // synthetic fields; map i has seed Derive(seed, i)
  uint64_t seed = 1;
  int width = 100;  // cells
  int height = 100;
  double hurst = 0.7;
  // "none": fields as generated (the evaluation); "scurve": each map passed through an S-curve
  // with a random threshold_value in [0.2, 0.8] and curve_power in [0.5, 8] (log-uniform), as
  // in the paper's parameter selection.
  std::string map_transform = "none";
  // How the fields are generated (fields/fbm.h): "linear" (the exact linear correction),
  // "product" (Kroese & Botev's listing's ξ₁ξ₂·x·y) or "window" (linear, a width × height
  // window of a field window_factor times as wide and high).
  std::string field_generator = "linear";
  int window_factor = 4;
  std::vector<RunSpec> runs;  // the configurations; every one runs on every map
  SimulationOptions simulation;
  int jobs = 0;  // parallel runs; 0 = one per hardware thread
  std::string out_dir = "study";
  std::string dump_dir;  // when set: truth and reconstruction at each milestone

  // The paper's full set: 100 maps; spiral; PtP and SBS at 1, 2, 4, 8, 16 agents; SBS at
  // 4 agents on each obstacle set; with the readings of the paper chosen in docs/study.md.
  static StudyConfig Paper();
  // --paper's readings of the fields, CA and spiral with the team readings of the paper's text
  // (its current-goal weights, a clump at the centre, PtP by A*): the base of
  // `bionic study --ablation --ablation-set team`.
  static StudyConfig PaperTeamBase();
  // The same set with every reading at its first default (the configuration of --paper before
  // the ablation): the base of `bionic study --ablation`.
  static StudyConfig PaperFirstReadings();
  // The FbmOptions of the study's fields.
  fields::FbmOptions FieldOptions() const;
  // Every strategy × agent count × obstacle set; the spiral only with one agent.
  static std::vector<RunSpec> CrossProduct(const std::vector<std::string>& strategies,
                                           const std::vector<int>& agents,
                                           const std::vector<std::string>& obstacles);
  // The parameter-selection factorial: SBS, one agent, every combination of `levels` for the
  // five score weights (step cost fixed).
  static std::vector<RunSpec> Factorial(const std::vector<double>& levels, double step_cost);

  // JSON form; also what the output folder records so a resumed study is the same study.
  nlohmann::json ToJson() const;
  static StatusOr<StudyConfig> FromJson(const nlohmann::json& json);
  static StatusOr<StudyConfig> FromJsonFile(const std::string& path);

  bool IsValid(std::string* error) const;
  // The part of the configuration that determines results (not jobs, not paths).
  nlohmann::json Fingerprint() const;
};

// Parsers of the switches' names (flags and configuration keys).
StatusOr<bool> ParseSpiralCoverage(const std::string& name);  // true: whole square
StatusOr<TimeModel> ParseTimeModel(const std::string& name);
StatusOr<LockstepKriging> ParseLockstepKriging(const std::string& name);  // step or reading

}  // namespace bionic::study
