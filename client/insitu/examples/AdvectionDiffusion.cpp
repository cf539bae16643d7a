#include "AdvectionDiffusion.h"

#include <algorithm>
#include <cmath>

namespace warpvis::insitu::example {

AnnulusAdvectionDiffusion::AnnulusAdvectionDiffusion(const AnnulusParams& p) : mP(p) {
  const auto& d = p.dims;
  mDphi = p.sector / double(d.ni - 1);
  mDr = (p.outerRadius - p.innerRadius) / double(d.nj - 1);
  mDz = p.height / double(d.nk - 1);
  // Stability of explicit Euler: advection CFL and the diffusion limit at the inner radius.
  const double adv = mDphi / std::max(p.omega, 1e-12);
  const double rmin = p.innerRadius * mDphi;
  const double diff = 1.0 / (2.0 * p.kappa * (1.0 / (mDr * mDr) + 1.0 / (rmin * rmin) + 1.0 / (mDz * mDz)));
  mDt = 0.4 * std::min(adv, diff);
  const auto n = static_cast<std::size_t>(d.nodes());
  mXyz.resize(n * 3);
  mT.assign(n, 0.0f);
  mNext.assign(n, 0.0f);
  mSource.assign(n, 0.0f);
  const double phiS = p.sector / 8.0, rS = 0.5 * (p.innerRadius + p.outerRadius), zS = 0.5 * p.height;
  const double xs = rS * std::cos(phiS), ys = rS * std::sin(phiS);
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j)
      for (std::int64_t i = 0; i < d.ni; ++i) {
        const auto idx = static_cast<std::size_t>(d.index(i, j, k));
        const double phi = double(i) * mDphi, r = p.innerRadius + double(j) * mDr, z = double(k) * mDz;
        const double x = r * std::cos(phi), y = r * std::sin(phi);
        mXyz[3 * idx] = x;
        mXyz[3 * idx + 1] = y;
        mXyz[3 * idx + 2] = z;
        const double dist2 = (x - xs) * (x - xs) + (y - ys) * (y - ys) + (z - zS) * (z - zS);
        mSource[idx] = static_cast<float>(p.sourceStrength * std::exp(-dist2 / (p.sourceWidth * p.sourceWidth)));
      }
}

grid::Zone AnnulusAdvectionDiffusion::zone() const {
  std::vector<glm::dvec3> c(mXyz.size() / 3);
  for (std::size_t n = 0; n < c.size(); ++n) c[n] = {mXyz[3 * n], mXyz[3 * n + 1], mXyz[3 * n + 2]};
  return *grid::Zone::create("annulus", mP.dims, std::move(c));
}

void AnnulusAdvectionDiffusion::step() {
  const auto& d = mP.dims;
  const double dt = mDt, kappa = mP.kappa, omega = mP.omega;
  const double idphi = 1.0 / mDphi, idr2 = 1.0 / (mDr * mDr), idz2 = 1.0 / (mDz * mDz);
  const std::int64_t si = 1, sj = d.ni, sk = d.ni * d.nj;
  for (std::int64_t k = 0; k < d.nk; ++k) {
    for (std::int64_t j = 0; j < d.nj; ++j) {
      const double r = mP.innerRadius + double(j) * mDr;
      // Radial faces: no flux through the walls.
      const double rm = j > 0 ? r - 0.5 * mDr : 0.0, rp = j + 1 < d.nj ? r + 0.5 * mDr : 0.0;
      const double iphi2 = 1.0 / (r * r * mDphi * mDphi);
      for (std::int64_t i = 0; i < d.ni; ++i) {
        const auto n = static_cast<std::size_t>(d.index(i, j, k));
        const double t = double(mT[n]);
        const double tw = i > 0 ? double(mT[n - si]) : 0.0;  // inflow T = 0
        const double te = i + 1 < d.ni ? double(mT[n + si]) : t;
        const double ts = j > 0 ? double(mT[n - static_cast<std::size_t>(sj)]) : t;
        const double tn = j + 1 < d.nj ? double(mT[n + static_cast<std::size_t>(sj)]) : t;
        const double tb = k > 0 ? double(mT[n - static_cast<std::size_t>(sk)]) : t;
        const double tt = k + 1 < d.nk ? double(mT[n + static_cast<std::size_t>(sk)]) : t;
        const double advection = -omega * (t - tw) * idphi;
        const double lap =
            (rp * (tn - t) - rm * (t - ts)) * idr2 / r + (te - 2.0 * t + tw) * iphi2 + (tt - 2.0 * t + tb) * idz2;
        mNext[n] = static_cast<float>(t + dt * (advection + kappa * lap + double(mSource[n])));
      }
    }
  }
  mT.swap(mNext);
  mTime += dt;
}

double AnnulusAdvectionDiffusion::heat() const {
  const auto& d = mP.dims;
  double sum = 0.0;
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j) {
      const double r = mP.innerRadius + double(j) * mDr;
      for (std::int64_t i = 0; i < d.ni; ++i) sum += double(mT[static_cast<std::size_t>(d.index(i, j, k))]) * r;
    }
  return sum * mDphi * mDr * mDz;
}

}  // namespace warpvis::insitu::example
