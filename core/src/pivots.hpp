#pragma once
// The test both graph paths apply to the pivots of their factorization of the reduced Laplacian.

#include <Eigen/Core>

namespace swarm::detail {

// Cholesky of an exactly singular block can still succeed on round-off (pivots of order
// N * eps relative to the largest); such a pivot means a zero eigenvalue, i.e. a disconnected
// graph. Genuine bridges this weak (w < 1e-13) lie far inside any barrier alpha > 0 anyway.
// `pivots` are the d_k of L D L^T (the squared diagonal of a Cholesky factor); a non-positive one
// fails too.
inline bool PivotsAreRegular(const Eigen::ArrayXd& pivots) {
  return pivots.size() == 0 || pivots.minCoeff() > 1e-13 * pivots.maxCoeff();
}

}  // namespace swarm::detail
