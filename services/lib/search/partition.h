// Dividing the field among the agents: the paper's Voronoi partition ("the domain being divided
// among the agents using Voronoi partitioning ... to ensure full map coverage without overlap"),
// with two decisions the paper leaves open:
//
// - Distance is walking distance over the free cells (8-neighbour moves, a diagonal only past
//   no corner of a wall, lengths 1 and √2), so a cell behind a wall belongs to the agent who can
//   walk to it soonest. Straight-line distance between cell centres is an option.
// - Agents standing on one cell share that cell's region, which is then split among them by
//   direction: each gets a wedge of equally many cells, turned towards where the agent stands
//   in the cell (its real position, when known), so k agents on one cell get k regions (as long
//   as the shared region has k cells) and two people a few metres apart are sent to different
//   sides.
#pragma once

#include <string>
#include <vector>

#include "fields/obstacles.h"
#include "search/cell.h"

namespace bionic::search {

enum class PartitionMetric {
  kWalking,    // walking distance around obstacles (the default)
  kEuclidean,  // straight line between cell centres, through walls
};

const char* PartitionMetricName(PartitionMetric m);

// One agent, as the partition sees it.
struct PartitionSeed {
  Cell cell;
  // Where the agent stands, in cell units on the grid: x = col + 0.5, y = row + 0.5 is the
  // centre of `cell` (the study's agents, and phones without a finer position, stand there).
  double x = 0.5;
  double y = 0.5;
  // Breaks ties between agents at the same place (the live system: the agent id).
  std::string id;

  static PartitionSeed AtCentre(Cell c, std::string id = "");
};

// owner[row * width + col] = index into `seeds` of the agent whose region holds the cell; −1
// for blocked cells and for free cells no agent can walk to. Every seed must stand on a free
// cell. Deterministic: the same seeds in the same order give the same partition.
std::vector<int> PartitionCells(const fields::ObstacleMask& obstacles,
                                const std::vector<PartitionSeed>& seeds, PartitionMetric metric);

}  // namespace bionic::search
