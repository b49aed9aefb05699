#pragma once
/// \file patch_recovery.hpp
/// Zienkiewicz-Zhu superconvergent patch recovery (Zienkiewicz & Zhu 1992, Int. J.
/// Numer. Meth. Eng. 33) of a continuous nodal field from element values of P1
/// triangles.
///
/// The FE stress is constant on each element and jumps between elements; its values at
/// the element centroids (the superconvergent points of linear triangles) are more
/// accurate than anywhere else. For each node a linear polynomial
///   s(x, y) = a0 + a1 (x - x_n) / h + a2 (y - y_n) / h
/// is fitted by least squares to the centroid values of the patch of elements around
/// the node, and a0 is the recovered nodal value. Boundary nodes, and nodes whose
/// one-ring is too small or too flat for the fit, take the two-ring patch. A linear
/// field is recovered exactly; a smooth one to second order, one order above the raw
/// element values.
///
/// The fit depends only on the current node positions, so `PatchRecovery` computes each
/// node's weights once per configuration and applies them to any number of components.
/// The weights are a few per node, so their storage is kept from one configuration to
/// the next (update): allocated afresh, it was most of the recovery's cost.
#include <vector>

#include "triangle_mesh.hpp"

namespace fsiv {

class PatchRecovery {
 public:
  explicit PatchRecovery(const TriangleMesh& mesh);
  /// The same with the mesh's topology given: node_elements(mesh), boundary_edges(mesh).
  PatchRecovery(const TriangleMesh& mesh, const std::vector<std::vector<int>>& around,
                const std::vector<std::array<int, 2>>& edges);
  /// Recomputes the weights for the mesh's current positions (and topology), reusing
  /// the storage: ZFM does this every step.
  void update(const TriangleMesh& mesh, const std::vector<std::vector<int>>& around,
              const std::vector<std::array<int, 2>>& edges);
  /// Nodal values from element values (one per element; std::invalid_argument otherwise).
  std::vector<double> recover(const std::vector<double>& element_values) const;

 private:
  struct Weight {
    int element;
    double w;
  };
  std::vector<std::vector<Weight>> weights_;  ///< per node
  size_t elements_ = 0;
};

}  // namespace fsiv
