#include "swarm/core/neighbour_grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace swarm {
namespace {

constexpr double kMaxCellsPerAxis = 1u << 30;

// Cells a hair larger than asked: floor((x - origin) / side) rounds, and with side = cell_m
// exactly two robots just under cell_m apart could land two cells apart.
constexpr double kCellMargin = 1.0 + 1e-9;

}  // namespace

NeighbourGrid::NeighbourGrid(const Positions& positions, double cell_m)
    : positions_(positions), cell_m_(cell_m) {
  assert(cell_m > 0.0 && std::isfinite(cell_m));
  assert(positions.allFinite());
  const Eigen::Index n = positions.cols();
  side_m_ = cell_m * kCellMargin;
  if (n > 0) {
    const Eigen::Vector2d lo = positions.rowwise().minCoeff();
    const Eigen::Vector2d hi = positions.rowwise().maxCoeff();
    origin_x_m_ = lo.x();
    origin_y_m_ = lo.y();
    side_m_ = std::max(side_m_, (hi - lo).maxCoeff() / kMaxCellsPerAxis * kCellMargin);
  }
  std::vector<std::pair<std::uint64_t, int>> entries(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto [cx, cy] = CellOf(static_cast<int>(k));
    entries[static_cast<std::size_t>(k)] = {KeyOf(cx, cy), static_cast<int>(k)};
  }
  std::sort(entries.begin(), entries.end());
  keys_.reserve(entries.size());
  robots_.reserve(entries.size());
  for (const auto& [key, robot] : entries) {
    keys_.push_back(key);
    robots_.push_back(robot);
  }
}

// Cells count from 1, so the neighbours of the first cell (0) are still valid keys.
std::pair<std::int64_t, std::int64_t> NeighbourGrid::CellOf(int k) const {
  const auto axis = [this](double v, double origin) {
    return static_cast<std::int64_t>(std::floor((v - origin) / side_m_)) + 1;
  };
  return {axis(positions_(0, k), origin_x_m_), axis(positions_(1, k), origin_y_m_)};
}

std::uint64_t NeighbourGrid::KeyOf(std::int64_t cx, std::int64_t cy) const {
  return (static_cast<std::uint64_t>(cy) << 32) | static_cast<std::uint64_t>(cx);
}

void NeighbourGrid::Candidates(int k, std::vector<int>& out) const {
  assert(k >= 0 && k < positions_.cols());
  out.clear();
  const auto [cx, cy] = CellOf(k);
  for (std::int64_t row = cy - 1; row <= cy + 1; ++row) {
    // Cells (cx - 1 .. cx + 1, row) are adjacent in key order.
    const auto first = std::lower_bound(keys_.begin(), keys_.end(), KeyOf(cx - 1, row));
    const auto last = std::upper_bound(first, keys_.end(), KeyOf(cx + 1, row));
    for (auto it = first; it != last; ++it) {
      const int j = robots_[static_cast<std::size_t>(it - keys_.begin())];
      if (j != k) out.push_back(j);
    }
  }
  std::sort(out.begin(), out.end());
}

std::vector<std::pair<int, int>> NeighbourGrid::PairsWithin(double radius_m) const {
  assert(radius_m <= cell_m_);
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> near;
  for (int i = 0; i < positions_.cols(); ++i) {
    Candidates(i, near);
    for (auto it = std::upper_bound(near.begin(), near.end(), i); it != near.end(); ++it) {
      if ((positions_.col(i) - positions_.col(*it)).norm() < radius_m) pairs.emplace_back(i, *it);
    }
  }
  return pairs;
}

}  // namespace swarm
