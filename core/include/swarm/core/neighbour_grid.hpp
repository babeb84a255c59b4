#pragma once
/// @file A uniform grid over robot positions: the robots near one robot, or every pair closer
/// than a radius, without looking at all N robots (or N^2 pairs).

#include <utility>
#include <vector>

#include "swarm/core/types.hpp"

namespace swarm {

/// Robots binned into square cells of side at least cell_m (world frame). Two robots closer than
/// cell_m lie in the same or adjacent cells, so every query looks at 3 x 3 cells. Building is a
/// counting sort of the robots by cell, O(N); a query costs O(robots in those cells). Holds a
/// copy of the positions; immutable once built, copyable and movable.
class NeighbourGrid {
 public:
  /// Bins `positions` (finite) into cells of side cell_m > 0, metres. The cells cover the
  /// bounding box; where that would take more than about 4 N cells (a swarm spread far apart)
  /// they are made larger, which keeps every query correct and only makes it look at more robots.
  NeighbourGrid(const Positions& positions, double cell_m);

  /// Every robot j != k in the 3 x 3 cells around robot k, ascending: a superset of the robots
  /// closer than cell_m() to it. Replaces `out`'s contents.
  void Candidates(int k, std::vector<int>& out) const;

  /// Every pair (i, j), i < j, with |x_i - x_j| < radius_m, sorted by (i, j). The distance is
  /// computed as (x_i - x_j).norm(), as the dense code does. Requires radius_m <= cell_m().
  std::vector<std::pair<int, int>> PairsWithin(double radius_m) const;

  /// The requested cell side, metres: the largest radius the queries cover.
  double cell_m() const { return cell_m_; }
  /// The positions the grid was built from.
  const Positions& positions() const { return positions_; }

 private:
  // Calls visit(first, last) for the robots_ ranges of the 3 x 3 cells around robot k.
  template <typename Visit>
  void ForEachNearbyRange(int k, const Visit& visit) const;

  Positions positions_;
  double cell_m_ = 0.0;
  int columns_ = 1;              // cells along x
  int rows_ = 1;                 // cells along y
  std::vector<int> cell_of_;     // robot -> cell (row-major)
  std::vector<int> cell_start_;  // cell -> first entry of robots_ (columns_ * rows_ + 1)
  std::vector<int> robots_;      // robots by cell, ascending within a cell
};

}  // namespace swarm
