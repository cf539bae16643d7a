#pragma once
// The example simulation: advection–diffusion of a temperature T on a sector of a cylindrical
// annulus (a curvilinear grid: i in azimuth φ, j in radius r, k along z),
//   ∂T/∂t + Ω ∂T/∂φ = κ ∇²T + S,   ∇²T = (1/r) ∂r(r ∂r T) + (1/r²) ∂φφ T + ∂zz T,
// solid-body rotation Ω carrying a heat source's plume around the annulus. First-order upwind
// advection, second-order conservative diffusion, explicit Euler at a stable time step; T = 0
// flows in at φ = 0, zero gradient at φ = Φ, no flux through the walls r = r0, r1, z = 0, H.

#include <warpvis/grid/CurvilinearGrid.h>

#include <vector>

namespace warpvis::insitu::example {

struct AnnulusParams {
  grid::Dims dims{64, 64, 32};
  double innerRadius = 1.0, outerRadius = 3.0, height = 2.0;
  double sector = 1.5 * 3.14159265358979323846;  // Φ, radians
  double omega = 1.0;                            // rad per time unit
  double kappa = 0.01;
  double sourceStrength = 20.0;  // Gaussian source at φ = Φ/8, r = mid, z = mid
  double sourceWidth = 0.25;
};

class AnnulusAdvectionDiffusion {
 public:
  explicit AnnulusAdvectionDiffusion(const AnnulusParams& params);
  const AnnulusParams& params() const { return mP; }
  // Node coordinates, x y z interleaved (i fastest), and as a Zone.
  const std::vector<double>& coordinates() const { return mXyz; }
  grid::Zone zone() const;

  void step();  // one explicit time step of dt()
  double time() const { return mTime; }
  double dt() const { return mDt; }
  const std::vector<float>& temperature() const { return mT; }
  double heat() const;  // ∫T dV (grows by the source, leaves at φ = Φ)

 private:
  AnnulusParams mP;
  double mDphi, mDr, mDz, mDt, mTime = 0.0;
  std::vector<double> mXyz;
  std::vector<float> mT, mNext, mSource;
};

}  // namespace warpvis::insitu::example
