#pragma once
/// @file A uniform grid over robot positions: the robots near one robot, or every pair closer
/// than a radius, without looking at all N robots (or N^2 pairs).

#include <cstdint>
#include <utility>
#include <vector>

#include "swarm/core/types.hpp"

namespace swarm {

/// Robots binned into square cells of side at least cell_m (world frame). Two robots closer than
/// cell_m lie in the same or adjacent cells, so every query looks at 3 x 3 cells. Building sorts
/// the robots by cell, O(N log N); a query costs O(robots in those cells). Holds a copy of the
/// positions; immutable once built, copyable and movable.
class NeighbourGrid {
 public:
  /// Bins `positions` (finite) into cells of side cell_m > 0, metres. The cells are made larger
  /// if the bounding box would need more than 2^30 of them along an axis (a huge spread), which
  /// keeps every query correct and only makes it look at more robots.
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
  std::uint64_t KeyOf(std::int64_t cx, std::int64_t cy) const;
  std::pair<std::int64_t, std::int64_t> CellOf(int k) const;

  Positions positions_;
  double cell_m_ = 0.0;
  double side_m_ = 0.0;  // the cell side actually used (>= cell_m_)
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  std::vector<std::uint64_t> keys_;  // sorted cell keys, one per robot
  std::vector<int> robots_;          // robot of each entry of keys_ (ascending within a cell)
};

}  // namespace swarm
