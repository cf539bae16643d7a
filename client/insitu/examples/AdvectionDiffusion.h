#pragma once
// The example simulation: advection–diffusion of a temperature T on a sector of a cylindrical
// annulus (a curvilinear grid: i in azimuth φ, j in radius r, k along z),
//   ∂T/∂t + Ω ∂T/∂φ = κ ∇²T + S,   ∇²T = (1/r) ∂r(r ∂r T) + (1/r²) ∂φφ T + ∂zz T,
// solid-body rotation Ω carrying a heat source's plume around the annulus. First-order upwind
// advection, second-order conservative diffusion, explicit Euler at a stable time step; T = 0
// flows in at φ = 0, zero gradient at φ = Φ, no flux through the walls r = r0, r1, z = 0, H.
//
// Decomposed for a parallel run: rank r of R owns the node planes k ∈ [k0, k1) of the global
// grid (an even split in k) and holds one ghost plane on each side that has a neighbour; after
// every step the ranks swap their edge planes (exchange: MPI in the example, copies in the
// tests). Each node's update reads the same neighbour values in the same order as the single
// run's, so the decomposed run's values equal the single run's bit for bit. What a rank
// publishes is its zone: its owned planes and the next rank's first one, so the ranks' zones
// abut on shared node planes as the blocks of a multi-block grid do.

#include <warpvis/grid/CurvilinearGrid.h>

#include <span>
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

struct Slab {
  int rank = 0, ranks = 1;
};

class AnnulusAdvectionDiffusion {
 public:
  // The whole annulus (one rank), or rank slab.rank's part of it; ranks ≤ dims.nk − 1.
  explicit AnnulusAdvectionDiffusion(const AnnulusParams& params, Slab slab = {});
  const AnnulusParams& params() const { return mP; }
  const Slab& slab() const { return mSlab; }
  // The published zone: its dims, node coordinates (x y z interleaved, i fastest), as a Zone.
  grid::Dims zoneDims() const;
  const std::vector<double>& coordinates() const { return mZoneXyz; }
  grid::Zone zone() const;

  void step();  // one explicit time step of dt() over the owned planes
  double time() const { return mTime; }
  double dt() const { return mDt; }
  // The zone's temperatures (owned planes and, but on the last rank, the next rank's first
  // plane: current after exchange()).
  std::span<const float> temperature() const;
  double heat() const;  // ∫T dV over the owned planes (the ranks' sum is the whole annulus')

  // Halo exchange: the owned edge planes to send to the lower / upper neighbour, and the ghost
  // planes to fill from them (empty where there is no neighbour).
  std::span<const float> firstOwnedPlane() const;
  std::span<const float> lastOwnedPlane() const;
  std::span<float> lowerGhost();
  std::span<float> upperGhost();

 private:
  std::size_t local(std::int64_t i, std::int64_t j, std::int64_t k) const;  // global k
  std::span<float> plane(std::int64_t k);
  std::span<const float> plane(std::int64_t k) const;

  AnnulusParams mP;
  Slab mSlab;
  std::int64_t mK0 = 0, mK1 = 0;  // owned planes [mK0, mK1)
  std::int64_t mLo = 0, mHi = 0;  // held planes [mLo, mHi): owned and ghosts
  double mDphi, mDr, mDz, mDt, mTime = 0.0;
  std::vector<double> mZoneXyz;
  std::vector<float> mT, mNext, mSource;  // held planes
};

// The halo exchange of slabs held in one process (ranks 0..R−1 in order): what MPI_Sendrecv
// does between processes, as copies. Used by the tests and by the example's --blocks.
void exchangeHalos(std::vector<AnnulusAdvectionDiffusion>& slabs);

}  // namespace warpvis::insitu::example
