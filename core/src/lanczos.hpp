#pragma once
// The largest eigenpair of a symmetric positive semi-definite operator given by its action:
// Lanczos with full reorthogonalization and thick restarts (Wu & Simon; the symmetric case of
// Stewart's Krylov-Schur). Internal to the sparse lambda2.

#include <Eigen/Core>
#include <cstdint>
#include <functional>

namespace swarm::detail {

struct LanczosOptions {
  int basis = 24;     // Krylov vectors kept before a restart
  int keep = 6;       // Ritz vectors kept across a restart
  int min_steps = 8;  // operator applications before convergence may be declared
  int max_applications = 400;
  double tolerance = 1e-10;  // converged when |A y - theta y| <= tolerance * theta, or stalled
};

struct Eigenpair {
  double value = 0.0;
  Eigen::VectorXd vector;  // unit
  int applications = 0;
  bool converged = false;
};

// `apply(x, y)` sets y = A x; `dimension` is the rank of A on the space `start` lives in (the
// Krylov space cannot grow beyond it). `start` must be non-zero. Deterministic.
Eigenpair LargestEigenpair(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& apply,
    const Eigen::VectorXd& start, Eigen::Index dimension, const LanczosOptions& options = {});

// n pseudo-random entries in [-0.5, 0.5) (splitmix64 from `seed`): the same on every platform.
Eigen::VectorXd PseudoRandomVector(Eigen::Index n, std::uint64_t seed);

}  // namespace swarm::detail
