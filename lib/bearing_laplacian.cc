#include "lib/bearing_laplacian.h"

namespace bearing_cert {

Eigen::SparseMatrix<double> IncidenceMatrix(int n, const std::vector<Edge>& edges) {
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k < edges.size(); ++k) {
    t.emplace_back(static_cast<int>(k), edges[k].i, -1.0);
    t.emplace_back(static_cast<int>(k), edges[k].j, 1.0);
  }
  Eigen::SparseMatrix<double> H(static_cast<Eigen::Index>(edges.size()), n);
  H.setFromTriplets(t.begin(), t.end());
  return H;
}

Eigen::SparseMatrix<double> GraphLaplacian(int n, const std::vector<Edge>& edges) {
  std::vector<Eigen::Triplet<double>> t;
  for (const Edge& e : edges) {
    t.emplace_back(e.i, e.i, 1.0);
    t.emplace_back(e.j, e.j, 1.0);
    t.emplace_back(e.i, e.j, -1.0);
    t.emplace_back(e.j, e.i, -1.0);
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace bearing_cert
