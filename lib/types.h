// Eigen aliases used throughout bearing-cert.
#pragma once

#include <Eigen/Dense>

namespace bearing_cert {

template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
using VecX = Vec<double>;
using MatX = Mat<double>;

/// An undirected edge, oriented from `i` (tail) to `j` (head).
struct Edge {
  int i = 0;
  int j = 0;
};

}  // namespace bearing_cert
