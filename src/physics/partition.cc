#include "physics/partition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>
#include <utility>

#include "common/error.h"

namespace formation {
namespace {

// Grid coordinates are clamped here: robots this far out are in one outer column, which is
// slower for them but never wrong.
constexpr double kGridLimit = 1e15;

int Root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// Joins the groups of i and j under the smaller root, so that a root is its group's smallest
// index whatever order the links come in.
void Join(std::vector<int>& parent, int i, int j) {
  const int a = Root(parent, i), b = Root(parent, j);
  if (a < b) parent[b] = a;
  if (b < a) parent[a] = b;
}

}  // namespace

std::vector<int> ContactGroups(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& reach) {
  FORMATION_DEMAND(x.size() == y.size() && x.size() == reach.size());
  const int n = static_cast<int>(x.size());
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> placed;
  double widest = 0.0;
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(reach[i]) && reach[i] >= 0) {
      placed.push_back(i);
      widest = std::max(widest, reach[i]);
    }
  }
  // Linked robots are less than 2 · widest apart, so they are in the same or adjacent squares.
  const double size = widest > 0.0 ? 2.0 * widest : 1.0;
  const auto square = [size](double coordinate) {
    return static_cast<std::int64_t>(
        std::floor(std::clamp(coordinate / size, -kGridLimit, kGridLimit)));
  };
  struct Entry {
    std::int64_t column, row;
    int robot;
    bool operator<(const Entry& other) const {
      return std::tie(column, row, robot) < std::tie(other.column, other.row, other.robot);
    }
  };
  std::vector<Entry> grid;
  grid.reserve(placed.size());
  for (const int i : placed) grid.push_back({square(x[i]), square(y[i]), i});
  std::sort(grid.begin(), grid.end());
  for (const Entry& entry : grid) {
    for (std::int64_t column = entry.column - 1; column <= entry.column + 1; ++column) {
      for (std::int64_t row = entry.row - 1; row <= entry.row + 1; ++row) {
        auto it = std::lower_bound(grid.begin(), grid.end(), Entry{column, row, -1});
        for (; it != grid.end() && it->column == column && it->row == row; ++it) {
          const int i = entry.robot, j = it->robot;
          if (j <= i) continue;  // each pair once
          if (std::hypot(x[i] - x[j], y[i] - y[j]) < reach[i] + reach[j]) Join(parent, i, j);
        }
      }
    }
  }
  std::vector<int> group(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) group[i] = Root(parent, i);
  return group;
}

std::vector<int> AssignWorlds(const std::vector<int>& group_of, int worlds,
                             const std::vector<int>& previous) {
  FORMATION_DEMAND(worlds >= 1 && previous.size() == group_of.size());
  const int n = static_cast<int>(group_of.size());
  // Members of each group, groups in the order of their smallest index.
  std::vector<std::vector<int>> members(static_cast<size_t>(n));
  std::vector<int> groups;
  for (int i = 0; i < n; ++i) {
    FORMATION_DEMAND(group_of[i] >= 0 && group_of[i] <= i);
    if (group_of[i] == i) groups.push_back(i);
    members[group_of[i]].push_back(i);
  }
  std::vector<int> world_of_group(static_cast<size_t>(n), -1);
  std::vector<long> load(static_cast<size_t>(worlds), 0);
  std::vector<long> votes(static_cast<size_t>(worlds), 0);
  for (const int g : groups) {
    std::fill(votes.begin(), votes.end(), 0);
    for (const int i : members[g]) {
      if (previous[i] >= 0 && previous[i] < worlds) ++votes[previous[i]];
    }
    const int best = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    if (votes[best] == 0) continue;
    world_of_group[g] = best;
    load[best] += static_cast<long>(members[g].size());
  }
  const auto emptiest = [&load]() {
    return static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
  };
  for (const int g : groups) {
    if (world_of_group[g] >= 0) continue;
    world_of_group[g] = emptiest();
    load[world_of_group[g]] += static_cast<long>(members[g].size());
  }
  // Each move takes s < gap robots from the fullest world to the emptiest, which lowers the sum
  // of squared loads: the loop ends.
  const long tolerance = std::max(1L, static_cast<long>(n) / (8L * worlds));
  for (;;) {
    const int full = static_cast<int>(std::max_element(load.begin(), load.end()) - load.begin());
    const int empty = emptiest();
    const long gap = load[full] - load[empty];
    if (gap <= tolerance) break;
    int chosen = -1;
    long chosen_miss = 0;
    for (const int g : groups) {  // the group that best halves the gap
      const long size = static_cast<long>(members[g].size());
      if (world_of_group[g] != full || size >= gap) continue;
      const long miss = std::abs(2 * size - gap);
      if (chosen < 0 || miss < chosen_miss) chosen = g, chosen_miss = miss;
    }
    if (chosen < 0) break;
    const long size = static_cast<long>(members[chosen].size());
    load[full] -= size;
    load[empty] += size;
    world_of_group[chosen] = empty;
  }
  std::vector<int> world(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) world[i] = world_of_group[group_of[i]];
  return world;
}

}  // namespace formation
