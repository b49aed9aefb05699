#include "patch_recovery.hpp"

#include "parallel.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>
#include <string>

namespace fsiv {

PatchRecovery::PatchRecovery(const TriangleMesh& m) : PatchRecovery(m, node_elements(m), boundary_edges(m)) {}

PatchRecovery::PatchRecovery(const TriangleMesh& m, const std::vector<std::vector<int>>& around,
                             const std::vector<std::array<int, 2>>& edges) {
  update(m, around, edges);
}

void PatchRecovery::update(const TriangleMesh& m, const std::vector<std::vector<int>>& around,
                           const std::vector<std::array<int, 2>>& edges) {
  weights_.resize(m.nodes());
  elements_ = m.elements();
  std::vector<bool> on_boundary(m.nodes(), false);
  for (const auto& e : edges) on_boundary[e[0]] = on_boundary[e[1]] = true;
  std::vector<Point2> centroid(m.elements());
  for (size_t e = 0; e < m.elements(); ++e)
    centroid[e] = (m.x[m.tri[e][0]] + m.x[m.tri[e][1]] + m.x[m.tri[e][2]]) / 3.0;

  // Each node's weights are its own: the nodes are split over the kernels' threads.
  parallel_for(static_cast<std::ptrdiff_t>(m.nodes()), static_cast<std::ptrdiff_t>(m.nodes()), [&](std::ptrdiff_t k) {
    const size_t n = static_cast<size_t>(k);
    if (around[n].empty()) {
      weights_[n].clear();
      return;
    }
    // Fit over a patch; widen to the two-ring if the node is on the boundary or the
    // normal matrix is poorly conditioned.
    auto fit = [&](const std::vector<int>& patch) -> bool {
      if (patch.size() < 3) return false;
      double h2 = 0;
      for (int e : patch) h2 = std::max(h2, (centroid[e] - m.x[n]).squaredNorm());
      if (h2 == 0) return false;
      const double inv_h = 1.0 / std::sqrt(h2);  // 1 / the largest distance (sqrt is monotone)
      // The normal matrix P^T P of the rows p_k = (1, dx_k, dy_k), summed directly.
      double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
      for (int e : patch) {
        const Point2 d = (centroid[e] - m.x[n]) * inv_h;
        sx += d.x();
        sy += d.y();
        sxx += d.x() * d.x();
        sxy += d.x() * d.y();
        syy += d.y() * d.y();
      }
      const double count = static_cast<double>(patch.size());
      // Its first column's cofactors, and the determinant by them.
      const double c0 = sxx * syy - sxy * sxy, c1 = sxy * sy - sx * syy, c2 = sx * sxy - sxx * sy;
      const double det = count * c0 + sx * c1 + sy * c2;
      // Poorly conditioned: lambda_min < 1e-6 lambda_max. The matrix is positive
      // semi-definite, so lambda_min / lambda_max >= det / trace^3, and the eigenvalues
      // are needed only when that bound does not settle it (a flat patch).
      const double trace = count + sxx + syy;
      if (!(det > 0)) return false;
      if (det < 1e-6 * trace * trace * trace) {
        Eigen::Matrix3d normal;
        normal << count, sx, sy, sx, sxx, sxy, sy, sxy, syy;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
        eig.computeDirect(normal, Eigen::EigenvaluesOnly);
        if (eig.eigenvalues()(0) < 1e-6 * eig.eigenvalues()(2)) return false;
      }
      // a = (P^T P)^-1 P^T s, so a0 = c . p_k s_k summed, c = (P^T P)^-1 e0 (the first
      // column of the symmetric inverse: cofactors over the determinant): the weights.
      const double w0 = c0 / det, w1 = c1 / det, w2 = c2 / det;
      weights_[n].clear();
      weights_[n].reserve(patch.size());
      for (int e : patch) {
        const Point2 d = (centroid[e] - m.x[n]) * inv_h;
        weights_[n].push_back({e, w0 + w1 * d.x() + w2 * d.y()});
      }
      return true;
    };
    if (!on_boundary[n] && fit(around[n])) return;
    std::vector<int> ring2;
    for (int e : around[n])
      for (int v : m.tri[e]) ring2.insert(ring2.end(), around[v].begin(), around[v].end());
    std::sort(ring2.begin(), ring2.end());
    ring2.erase(std::unique(ring2.begin(), ring2.end()), ring2.end());
    if (!fit(ring2)) {  // a lone or sliver patch: the plain average
      weights_[n].clear();
      for (int e : around[n]) weights_[n].push_back({e, 1.0 / around[n].size()});
    }
  });
}

std::vector<double> PatchRecovery::recover(const std::vector<double>& values) const {
  if (values.size() != elements_)
    throw std::invalid_argument("ZZ recovery: " + std::to_string(values.size()) + " element values for " +
                                std::to_string(elements_) + " elements");
  std::vector<double> nodal(weights_.size(), 0.0);
  parallel_for(static_cast<std::ptrdiff_t>(nodal.size()), static_cast<std::ptrdiff_t>(nodal.size()), [&](std::ptrdiff_t n) {
    for (const Weight& w : weights_[static_cast<size_t>(n)]) nodal[static_cast<size_t>(n)] += w.w * values[static_cast<size_t>(w.element)];
  });
  return nodal;
}

}  // namespace fsiv
