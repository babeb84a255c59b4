#include "swarm/core/neighbour_grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace swarm {
namespace {

// Cells a hair larger than asked: floor((x - origin) / side) rounds, and with side = cell_m
// exactly two robots just under cell_m apart could land two cells apart.
constexpr double kCellMargin = 1.0 + 1e-9;

}  // namespace

NeighbourGrid::NeighbourGrid(const Positions& positions, double cell_m)
    : positions_(positions), cell_m_(cell_m) {
  assert(cell_m > 0.0 && std::isfinite(cell_m));
  assert(positions.allFinite());
  const Eigen::Index n = positions.cols();
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  Eigen::Vector2d span = Eigen::Vector2d::Zero();
  if (n > 0) {
    lo = positions.rowwise().minCoeff();
    span = positions.rowwise().maxCoeff() - lo;
  }
  const double max_cells = 4.0 * static_cast<double>(n) + 16.0;
  double side = cell_m * kCellMargin;
  const auto cells_along = [&side](double extent) { return std::floor(extent / side) + 1.0; };
  while (cells_along(span.x()) * cells_along(span.y()) > max_cells) side *= 2.0;
  columns_ = static_cast<int>(cells_along(span.x()));
  rows_ = static_cast<int>(cells_along(span.y()));

  const auto index_along = [side](double v, double origin, int cells) {
    return std::min(static_cast<int>(std::floor((v - origin) / side)), cells - 1);
  };
  cell_of_.resize(static_cast<std::size_t>(n));
  cell_start_.assign(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_) + 1, 0);
  for (Eigen::Index k = 0; k < n; ++k) {
    const int cell = index_along(positions(1, k), lo.y(), rows_) * columns_ +
                     index_along(positions(0, k), lo.x(), columns_);
    cell_of_[static_cast<std::size_t>(k)] = cell;
    ++cell_start_[static_cast<std::size_t>(cell) + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  std::vector<int> next(cell_start_.begin(), cell_start_.end() - 1);
  robots_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    robots_[static_cast<std::size_t>(
        next[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(k)])]++)] =
        static_cast<int>(k);
  }
}

template <typename Visit>
void NeighbourGrid::ForEachNearbyRange(int k, const Visit& visit) const {
  assert(k >= 0 && k < positions_.cols());
  const int cell = cell_of_[static_cast<std::size_t>(k)];
  const int row = cell / columns_;
  const int column = cell % columns_;
  const int first_column = std::max(column - 1, 0);
  const int last_column = std::min(column + 1, columns_ - 1);
  for (int r = std::max(row - 1, 0); r <= std::min(row + 1, rows_ - 1); ++r) {
    // Cells (first_column .. last_column, r) are adjacent in robots_.
    const auto begin = static_cast<std::size_t>(r * columns_ + first_column);
    const auto end = static_cast<std::size_t>(r * columns_ + last_column) + 1;
    visit(robots_.begin() + cell_start_[begin], robots_.begin() + cell_start_[end]);
  }
}

void NeighbourGrid::Candidates(int k, std::vector<int>& out) const {
  out.clear();
  ForEachNearbyRange(k, [&](auto first, auto last) {
    for (auto it = first; it != last; ++it) {
      if (*it != k) out.push_back(*it);
    }
  });
  std::sort(out.begin(), out.end());
}

std::vector<std::pair<int, int>> NeighbourGrid::PairsWithin(double radius_m) const {
  assert(radius_m <= cell_m_);
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(8 * static_cast<std::size_t>(positions_.cols()));
  for (int i = 0; i < positions_.cols(); ++i) {
    const std::size_t first_of_i = pairs.size();
    ForEachNearbyRange(i, [&](auto first, auto last) {
      for (auto it = first; it != last; ++it) {
        if (*it > i && (positions_.col(i) - positions_.col(*it)).norm() < radius_m) {
          pairs.emplace_back(i, *it);
        }
      }
    });
    std::sort(pairs.begin() + static_cast<std::ptrdiff_t>(first_of_i), pairs.end());
  }
  return pairs;
}

}  // namespace swarm
