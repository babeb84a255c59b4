#pragma once
/// @file Seeded random configurations and finite-difference helpers shared by the core tests.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "swarm/core/bump.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/types.hpp"

namespace swarm::test {

/// The two parameter sets of the paper: Table I and the motivating example of section III.
inline const BumpParams kTableOne{0.7, 2.3};
inline const BumpParams kMotivating{0.2, 0.7};
inline const std::vector<BumpParams>& BothBumps() {
  static const std::vector<BumpParams> bumps{kTableOne, kMotivating};
  return bumps;
}

/// Options for RandomConnectedConfig. Step lengths are fractions of the transition band:
/// a new robot is placed at rho1 + t (rho2 - rho1) from a random earlier robot, t uniform in
/// [step_lo, step_hi], so every tree edge lies in (rho1, rho2) with a weight that is not
/// vanishingly small.
struct ConfigOptions {
  double step_lo = 0.05;
  double step_hi = 0.6;
  double min_separation_m = 0.0;  ///< Reject placements closer than this to any robot.
  /// Reject any pair whose distance lies within this fraction of (rho2 - rho1) of rho1 or rho2
  /// (keeps finite differences away from the flat ends of the bump; 0 disables).
  double end_margin = 0.0;
};

inline bool NearBandEnd(double d, const BumpParams& bump, double margin) {
  const double band = bump.rho2_m - bump.rho1_m;
  return std::abs(d - bump.rho1_m) < margin * band || std::abs(d - bump.rho2_m) < margin * band;
}

/// A connected random configuration of n robots ("random tree walk" placement), rejected and
/// redrawn until AnalyzeGraph reports it connected and all constraints hold.
inline Positions RandomConnectedConfig(std::mt19937& rng, int n, const BumpParams& bump,
                                       const ConfigOptions& opt = {}) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double band = bump.rho2_m - bump.rho1_m;
  for (int attempt = 0; attempt < 10000; ++attempt) {
    Positions x(2, n);
    x.col(0) = Eigen::Vector2d(unit(rng), unit(rng));
    bool ok = true;
    for (int k = 1; k < n && ok; ++k) {
      bool placed = false;
      for (int tries = 0; tries < 200 && !placed; ++tries) {
        const int parent = std::uniform_int_distribution<int>(0, k - 1)(rng);
        const double t = opt.step_lo + (opt.step_hi - opt.step_lo) * unit(rng);
        const double len = bump.rho1_m + t * band;
        const double phi = 2.0 * std::numbers::pi * unit(rng);
        const Eigen::Vector2d cand =
            x.col(parent) + len * Eigen::Vector2d(std::cos(phi), std::sin(phi));
        placed = true;
        for (int j = 0; j < k; ++j) {
          const double d = (cand - x.col(j)).norm();
          if (d < opt.min_separation_m ||
              (opt.end_margin > 0.0 && NearBandEnd(d, bump, opt.end_margin))) {
            placed = false;
            break;
          }
        }
        if (placed) x.col(k) = cand;
      }
      ok = placed;
    }
    if (!ok) continue;
    if (n >= 2 && !AnalyzeGraph(x, bump).connected) continue;
    return x;
  }
  return Positions(2, 0);  // never reached for sensible options; tests check the size
}

/// Robots spread on a disc of radius rho1 / 2: every pair within rho1, i.e. unit weights.
inline Positions CompleteGraphConfig(int n, double rho1, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Positions x(2, n);
  for (int k = 0; k < n; ++k) {
    Eigen::Vector2d p;
    do {
      p = Eigen::Vector2d(u(rng), u(rng));
    } while (p.norm() > 1.0);
    x.col(k) = 0.49 * rho1 * p;
  }
  return x;
}

/// n robots uniformly at random on a square of side `side_m` (connected or not).
inline Positions UniformConfig(std::mt19937& rng, int n, double side_m) {
  std::uniform_real_distribution<double> u(0.0, side_m);
  Positions x(2, n);
  for (int k = 0; k < n; ++k) x.col(k) = Eigen::Vector2d(u(rng), u(rng));
  return x;
}

/// Fourth-order central difference of a scalar function of one variable.
inline double CentralDifference(const std::function<double(double)>& f, double x, double h) {
  return (8.0 * (f(x + h) - f(x - h)) - (f(x + 2.0 * h) - f(x - 2.0 * h))) / (12.0 * h);
}

/// Finite-difference gradient of a swarm function V(positions) with respect to robot k.
inline Eigen::Vector2d FiniteDifferenceGradient(const std::function<double(const Positions&)>& v,
                                                const Positions& x, int k, double h) {
  Eigen::Vector2d g;
  for (int c = 0; c < 2; ++c) {
    g(c) = CentralDifference(
        [&](double value) {
          Positions y = x;
          y(c, k) = value;
          return v(y);
        },
        x(c, k), h);
  }
  return g;
}

/// Scientific notation for RecordProperty.
inline std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

/// |a - fd| <= rel * max(|fd|, floor), the comparison every gradient check uses.
inline bool GradientMatches(const Eigen::Vector2d& analytic, const Eigen::Vector2d& fd, double rel,
                            double floor) {
  return (analytic - fd).norm() <= rel * std::max(fd.norm(), floor);
}

}  // namespace swarm::test
