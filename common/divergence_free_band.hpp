#pragma once
/// \file divergence_free_band.hpp
/// The velocity a solid moves with, made divergence-free in the first cells outside it:
/// SLS's map (sls_solid.hpp) and ZFM's nodes (zfm_solid.hpp) both read the fluid's
/// velocity extended across the interface, and both use this fit.
///
/// Why (SLS): the map's Jacobian obeys d(det A^-1)/dt + u . grad(det A^-1) = -det A^-1 div u,
/// so wherever the map is tracked its material volume follows the divergence of the
/// velocity it moves with. Inside the solid that is the fluid's (cell averages of the MAC
/// faces, whose node divergence vanishes with the fluid's); outside it is the linear
/// extension along the normal, and where the two meet, under the sheared, converging
/// flow along the elastic wall of the cavity, the node divergence was +0.024 / -0.020 at
/// 51^2 and the wall's volume grew at first order in dx (sls/README.md).
/// Why (ZFM): the nodes near the surface read the same extension; its divergence
/// compressed the elements there each step, the volume correction moved the nodes back,
/// and the fluid kept flowing through the wall's surface (the cavity wall's creep;
/// zfm/README.md has the figures).
///
/// What: a stream function psi at the grid nodes, the flux form of the MAC velocity
///   psi(i, j+1) - psi(i, j) =  r_i u(i, j) dy          (x-face (i, j))
///   psi(i+1, j) - psi(i, j) = -r_{i+1/2} v(i, j) dx    (y-face (i, j))
/// (r = 1 planar; the Stokes stream function axisymmetric), fitted in least squares, in
/// velocity units, over the faces of the cells within `outside` cells outside and 2 cells
/// inside the interface:
///   - a face of a cell inside (phi_s < 0), or on the axis, to the fluid's velocity
///     there, with weight 1e6;
///   - any other face to the average of the extended cell velocity on its two sides (a
///     wall's face beside a cell outside: the one cell's). A wall bounds the fluid, not
///     the extension: held to the wall's zero flux, a gap of a cell between a body and a
///     moving wall left the fit no freedom, and the map in the gap moved with the fluid
///     the wall sheared (a soft disk carried against a lid at 64^2 blew up at t = 5.04;
///     it now completes to t = 8).
/// The normal equations are a graph Laplacian on the band's nodes (plus 1e-12 of its
/// diagonal for the free constant), solved with CHOLMOD. A cell outside in the band then
/// takes the average of its faces' fitted velocities, as the fluid's cells take theirs:
/// its node divergence vanishes. For a linear velocity (rigid motion), the extension is
/// exact, psi is quadratic and fits it exactly, so rigid motion is left as it was.
/// Cells inside, and cells beyond the band, keep the velocity they came with.
///
/// The matrix depends on the band's cells and on which faces are fixed, not on the
/// velocity, so while the interface stays in the same cells it is the same from step to
/// step: DivergenceFreeBand keeps its factor and then only solves (the elastic-wall
/// cavity at 201^2: the fit 5.7 ms a step with a factorization each step).
#include <memory>

#include "boundary.hpp"
#include "fields.hpp"

namespace fsiv {

class DivergenceFreeBand {
 public:
  DivergenceFreeBand();
  ~DivergenceFreeBand();
  DivergenceFreeBand(DivergenceFreeBand&&) noexcept;
  DivergenceFreeBand& operator=(DivergenceFreeBand&&) noexcept;

  /// Replaces (uc, vc) in the cells with 0 <= phi_s < outside * min spacing by the cell
  /// averages of the best divergence-free fit described above; `fluid` is the MAC
  /// velocity with its boundary values set. Refactors only when the fit's matrix
  /// changed since the last call. Throws std::runtime_error if CHOLMOD fails.
  void apply(const Grid& grid, const BoundaryConditions& bc, const VelocityField& fluid, const CellField& phi_s,
             double outside, CellField& uc, CellField& vc);
  /// How many times the matrix was factored (numerically) so far.
  int factorizations() const;

 private:
  struct Factor;
  std::unique_ptr<Factor> factor_;
};

/// The fit once, without a kept factor.
void make_band_divergence_free(const Grid& grid, const BoundaryConditions& bc, const VelocityField& fluid,
                               const CellField& phi_s, double outside, CellField& uc, CellField& vc);

}  // namespace fsiv
