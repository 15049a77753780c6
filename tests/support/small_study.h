// Studies small enough for a test: a few square open maps, short runs, two jobs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "study/study_config.h"

namespace bionic::testing {

struct SmallStudyShape {
  int maps = 2;
  uint64_t seed = 3;
  int cells = 40;  // width and height of each map, cells
  int total_steps = 60;
  // Each with 1 and 2 agents, no obstacles.
  std::vector<std::string> strategies = {"spiral", "ptp", "sbs"};
};

inline study::StudyConfig SmallStudyOf(const SmallStudyShape& shape, const std::string& out) {
  study::StudyConfig config;
  config.maps = shape.maps;
  config.seed = shape.seed;
  config.width = config.height = shape.cells;
  config.simulation.total_steps = shape.total_steps;
  config.runs = study::StudyConfig::CrossProduct(shape.strategies, {1, 2}, {"none"});
  config.jobs = 2;
  config.out_dir = out;
  return config;
}

}  // namespace bionic::testing
