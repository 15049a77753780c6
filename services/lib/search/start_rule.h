// Where a team starts: the rule that gives N agents their first cells, shared by the study
// (every run's start), the simulated agents and the live planner (a field session's start
// spots, each person's first goal).
//
// The paper's simulation does not say where a team starts; its field experiment compared the
// centre, the edges, random spots and users' choice, and found the start matters. Every rule
// gives distinct free cells: the free cell nearest each of the rule's points, in order.
//
//   StatusOr<StartRule> rule = StartRule::Parse("ring:15");
//   StatusOr<std::vector<Cell>> cells = StartCells(*rule, obstacles, /*agents=*/4, seed);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "fields/obstacles.h"
#include "search/cell.h"

namespace bionic::search {

enum class StartKind {
  kCentre,  // the free cells nearest the centre, one per cell: a clump
  kSpread,  // the centres of a ⌈√N⌉-column lattice of equal tiles over the field
  kEdges,   // evenly along the border, from the middle of the first row
  kRandom,  // distinct free cells drawn uniformly (seeded)
  kRing,    // N points evenly on a circle around the centre (one agent: the centre)
  kFile,    // "col,row" lines of a CSV file (header optional); the first N are used
};

struct StartRule {
  StartKind kind = StartKind::kCentre;
  // kRing: the circle's radius, cells. A ring wider than the field is clamped to its border.
  // 0 means "a default for the field": 0.15 × the shorter side (15 cells on the study's
  // 100 × 100 maps), at least one cell.
  double ring_radius_cells = 0.0;
  std::string file;  // kFile: the CSV's path

  // "centre", "spread", "edges", "random", "ring", "ring:R" (R in cells, > 0) or "file:PATH".
  static StatusOr<StartRule> Parse(const std::string& name);
  // The inverse of Parse: "ring:15", "file:starts.csv", "centre".
  std::string Name() const;
  // The radius a ring has on a width × height field, cells.
  double RingRadius(int width, int height) const;

  bool operator==(const StartRule& o) const {
    return kind == o.kind && ring_radius_cells == o.ring_radius_cells && file == o.file;
  }
  bool operator!=(const StartRule& o) const { return !(*this == o); }
};

// The names Parse takes, for help texts: "centre, spread, edges, random, ring[:R], file:PATH".
const char* StartRuleNames();

// The free cells nearest the centre, one per cell, nearest first.
std::vector<Cell> CentreCells(const fields::ObstacleMask& obstacles, int agents);

// `agents` distinct free cells by `rule`, each the free cell nearest the rule's point (in
// order), fewer only when the field has fewer free cells. `seed` draws kRandom.
StatusOr<std::vector<Cell>> StartCells(const StartRule& rule, const fields::ObstacleMask& obstacles,
                                       int agents, uint64_t seed);

}  // namespace bionic::search
