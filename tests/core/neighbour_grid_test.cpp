// Tests for swarm/core/neighbour_grid.hpp: the grid finds exactly what the all-pairs scan finds.

#include "swarm/core/neighbour_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "random_config.hpp"

namespace swarm {
namespace {

std::vector<std::pair<int, int>> BruteForcePairs(const Positions& x, double radius) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < x.cols(); ++i) {
    for (int j = i + 1; j < x.cols(); ++j) {
      if ((x.col(i) - x.col(j)).norm() < radius) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

// Every robot closer than cell_m to k is a candidate; candidates are ascending, unique, not k.
void ExpectCandidatesCoverTheDisc(const NeighbourGrid& grid) {
  const Positions& x = grid.positions();
  std::vector<int> near;
  for (int k = 0; k < x.cols(); ++k) {
    grid.Candidates(k, near);
    EXPECT_TRUE(std::is_sorted(near.begin(), near.end()));
    EXPECT_EQ(std::adjacent_find(near.begin(), near.end()), near.end());
    EXPECT_EQ(std::find(near.begin(), near.end(), k), near.end());
    for (int j = 0; j < x.cols(); ++j) {
      if (j == k || (x.col(k) - x.col(j)).norm() >= grid.cell_m()) continue;
      EXPECT_TRUE(std::binary_search(near.begin(), near.end(), j)) << k << " misses " << j;
    }
  }
}

TEST(NeighbourGrid, PairsEqualTheAllPairsScan) {
  std::mt19937 rng(41);
  for (const double cell : {0.7, 2.3}) {
    for (const int n : {0, 1, 2, 3, 17, 200}) {
      for (const double side : {0.5, 5.0, 40.0}) {
        Positions x = test::UniformConfig(rng, n, side);
        x.array() -= side / 2.0;  // negative coordinates too
        const NeighbourGrid grid(x, cell);
        EXPECT_EQ(grid.PairsWithin(cell), BruteForcePairs(x, cell)) << n << " " << side;
        EXPECT_EQ(grid.PairsWithin(0.5 * cell), BruteForcePairs(x, 0.5 * cell));
        ExpectCandidatesCoverTheDisc(grid);
      }
    }
  }
}

TEST(NeighbourGrid, PairsAtCellBoundariesAndExactlyAtTheRadius) {
  // A lattice with spacing exactly the cell side: neighbours at exactly the radius are not
  // pairs (strict <), the diagonal ones neither; just below the radius they are.
  const double cell = 2.3;
  for (const double spacing : {cell, std::nextafter(cell, 0.0), 0.5 * cell}) {
    Positions x(2, 36);
    for (int k = 0; k < 36; ++k) x.col(k) = Eigen::Vector2d(spacing * (k % 6), spacing * (k / 6));
    const NeighbourGrid grid(x, cell);
    EXPECT_EQ(grid.PairsWithin(cell), BruteForcePairs(x, cell)) << spacing;
    ExpectCandidatesCoverTheDisc(grid);
  }
}

TEST(NeighbourGrid, CoincidentRobotsAndAHugeSpread) {
  Positions same = Positions::Constant(2, 10, 3.0);
  EXPECT_EQ(NeighbourGrid(same, 1.0).PairsWithin(1.0).size(), 45u);
  // Two clusters 1e12 m apart: the cells grow (2^30 per axis at most), queries stay exact.
  std::mt19937 rng(42);
  Positions x(2, 40);
  x.leftCols(20) = test::UniformConfig(rng, 20, 3.0);
  x.rightCols(20) = test::UniformConfig(rng, 20, 3.0).array() + 1e12;
  const NeighbourGrid grid(x, 1.0);
  EXPECT_EQ(grid.PairsWithin(1.0), BruteForcePairs(x, 1.0));
  ExpectCandidatesCoverTheDisc(grid);
}

}  // namespace
}  // namespace swarm
