#include "search/astar.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace bionic::search {

int Neighbours(const fields::ObstacleMask& obstacles, Cell c, Cell out[8]) {
  static const int kDc[8] = {1, 0, -1, 0, 1, -1, -1, 1};
  static const int kDr[8] = {0, 1, 0, -1, 1, 1, -1, -1};
  int count = 0;
  for (int k = 0; k < 8; ++k) {
    const Cell n{c.col + kDc[k], c.row + kDr[k]};
    if (!obstacles.Free(n.col, n.row)) continue;
    if (k >= 4 &&
        (!obstacles.Free(c.col + kDc[k], c.row) || !obstacles.Free(c.col, c.row + kDr[k]))) {
      continue;  // no corner cutting
    }
    out[count++] = n;
  }
  return count;
}

PathResult StraightPath(const fields::ObstacleMask& obstacles, Cell start, Cell goal) {
  PathResult result;
  if (!obstacles.Free(start.col, start.row) || !obstacles.Free(goal.col, goal.row)) return result;
  const int dc = goal.col - start.col, dr = goal.row - start.row;
  const int steps = ChebyshevSteps(start, goal);
  result.path.push_back(start);
  for (int i = 1; i <= steps; ++i) {
    const Cell next{start.col + static_cast<int>(std::lround(static_cast<double>(i) * dc / steps)),
                    start.row + static_cast<int>(std::lround(static_cast<double>(i) * dr / steps))};
    const Cell& here = result.path.back();
    const bool diagonal = next.col != here.col && next.row != here.row;
    if (!obstacles.Free(next.col, next.row) ||
        (diagonal &&
         (!obstacles.Free(next.col, here.row) || !obstacles.Free(here.col, next.row)))) {
      return PathResult{};
    }
    result.path.push_back(next);
  }
  result.found = true;
  result.cost = steps;
  return result;
}

PathResult ShortestPath(const fields::ObstacleMask& obstacles,
                        const std::vector<double>& enter_cost, double min_enter_cost, Cell start,
                        Cell goal) {
  PathResult result;
  if (!obstacles.Free(start.col, start.row) || !obstacles.Free(goal.col, goal.row)) return result;
  const int w = obstacles.width;
  const size_t cells = obstacles.blocked.size();
  auto index = [w](Cell c) { return static_cast<size_t>(c.row) * w + c.col; };
  const double inf = std::numeric_limits<double>::infinity();
  // Per thread, so that a search allocates nothing (study runs plan on several threads).
  thread_local std::vector<double> g;
  thread_local std::vector<int> parent;
  g.assign(cells, inf);
  parent.assign(cells, -1);

  // Entries carry the g they were pushed with; one whose g is no longer the node's best is
  // stale and skipped. Pushing again whenever g improves is what reopens closed nodes.
  struct Entry {
    double f;
    int h_steps;
    double g;
    size_t node;
    bool operator>(const Entry& o) const {
      if (f != o.f) return f > o.f;
      if (h_steps != o.h_steps) return h_steps > o.h_steps;
      return node > o.node;
    }
  };
  // A binary heap on a reused vector: std::priority_queue's own algorithm (push_heap, pop_heap
  // with the same order), so entries come off in the same order.
  thread_local std::vector<Entry> open;
  open.clear();
  const std::greater<Entry> later;
  auto push = [&](const Entry& e) {
    open.push_back(e);
    std::push_heap(open.begin(), open.end(), later);
  };
  const size_t s = index(start), t = index(goal);
  g[s] = 0.0;
  const int h0 = ChebyshevSteps(start, goal);
  push({min_enter_cost * h0, h0, 0.0, s});
  Cell next[8];
  while (!open.empty()) {
    std::pop_heap(open.begin(), open.end(), later);
    const Entry top = open.back();
    open.pop_back();
    const size_t u = top.node;
    if (top.g != g[u]) continue;
    ++result.expanded;
    if (u == t) break;
    const Cell cu{static_cast<int>(u % w), static_cast<int>(u / w)};
    const int count = Neighbours(obstacles, cu, next);
    for (int k = 0; k < count; ++k) {
      const size_t v = index(next[k]);
      const double candidate = g[u] + enter_cost[v];
      if (candidate < g[v]) {
        g[v] = candidate;
        parent[v] = static_cast<int>(u);
        const int hv = ChebyshevSteps(next[k], goal);
        push({candidate + min_enter_cost * hv, hv, candidate, v});
      }
    }
  }
  if (!std::isfinite(g[t])) return result;
  result.found = true;
  result.cost = g[t];
  for (int v = static_cast<int>(t); v != -1; v = parent[v]) {
    result.path.push_back({v % w, v / w});
    if (static_cast<size_t>(v) == s) break;
  }
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

}  // namespace bionic::search
