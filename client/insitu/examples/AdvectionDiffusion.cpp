#include "AdvectionDiffusion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace warpvis::insitu::example {

AnnulusAdvectionDiffusion::AnnulusAdvectionDiffusion(const AnnulusParams& p, Slab slab) : mP(p), mSlab(slab) {
  const auto& d = p.dims;
  if (slab.ranks < 1 || slab.rank < 0 || slab.rank >= slab.ranks || slab.ranks > d.nk - 1) {
    throw std::invalid_argument("AnnulusAdvectionDiffusion: rank " + std::to_string(slab.rank) + " of " +
                                std::to_string(slab.ranks) + " cannot split " + std::to_string(d.nk) + " planes");
  }
  mK0 = d.nk * slab.rank / slab.ranks;
  mK1 = d.nk * (slab.rank + 1) / slab.ranks;
  mLo = std::max<std::int64_t>(mK0 - 1, 0);
  mHi = std::min<std::int64_t>(mK1 + 1, d.nk);
  mDphi = p.sector / double(d.ni - 1);
  mDr = (p.outerRadius - p.innerRadius) / double(d.nj - 1);
  mDz = p.height / double(d.nk - 1);
  // Stability of explicit Euler: advection CFL and the diffusion limit at the inner radius.
  const double adv = mDphi / std::max(p.omega, 1e-12);
  const double rmin = p.innerRadius * mDphi;
  const double diff = 1.0 / (2.0 * p.kappa * (1.0 / (mDr * mDr) + 1.0 / (rmin * rmin) + 1.0 / (mDz * mDz)));
  mDt = 0.4 * std::min(adv, diff);
  const auto held = static_cast<std::size_t>(d.ni * d.nj * (mHi - mLo));
  mT.assign(held, 0.0f);
  mNext.assign(held, 0.0f);
  mSource.assign(held, 0.0f);
  const grid::Dims zd = zoneDims();
  mZoneXyz.resize(static_cast<std::size_t>(zd.nodes()) * 3);
  const double phiS = p.sector / 8.0, rS = 0.5 * (p.innerRadius + p.outerRadius), zS = 0.5 * p.height;
  const double xs = rS * std::cos(phiS), ys = rS * std::sin(phiS);
  for (std::int64_t k = mLo; k < mHi; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j)
      for (std::int64_t i = 0; i < d.ni; ++i) {
        const double phi = double(i) * mDphi, r = p.innerRadius + double(j) * mDr, z = double(k) * mDz;
        const double x = r * std::cos(phi), y = r * std::sin(phi);
        const double dist2 = (x - xs) * (x - xs) + (y - ys) * (y - ys) + (z - zS) * (z - zS);
        mSource[local(i, j, k)] =
            static_cast<float>(p.sourceStrength * std::exp(-dist2 / (p.sourceWidth * p.sourceWidth)));
        if (k < mK0 || k >= mK0 + zd.nk) continue;
        const auto n = static_cast<std::size_t>(zd.index(i, j, k - mK0));
        mZoneXyz[3 * n] = x;
        mZoneXyz[3 * n + 1] = y;
        mZoneXyz[3 * n + 2] = z;
      }
}

grid::Dims AnnulusAdvectionDiffusion::zoneDims() const {
  // Owned planes, and the next rank's first one (shared) but on the last rank.
  return {mP.dims.ni, mP.dims.nj, std::min(mK1 + 1, mP.dims.nk) - mK0};
}

std::size_t AnnulusAdvectionDiffusion::local(std::int64_t i, std::int64_t j, std::int64_t k) const {
  return static_cast<std::size_t>(i + mP.dims.ni * (j + mP.dims.nj * (k - mLo)));
}

std::span<float> AnnulusAdvectionDiffusion::plane(std::int64_t k) {
  const auto n = static_cast<std::size_t>(mP.dims.ni * mP.dims.nj);
  return {mT.data() + local(0, 0, k), n};
}

std::span<const float> AnnulusAdvectionDiffusion::plane(std::int64_t k) const {
  const auto n = static_cast<std::size_t>(mP.dims.ni * mP.dims.nj);
  return {mT.data() + local(0, 0, k), n};
}

std::span<const float> AnnulusAdvectionDiffusion::firstOwnedPlane() const {
  return mK0 > 0 ? plane(mK0) : std::span<const float>();
}
std::span<const float> AnnulusAdvectionDiffusion::lastOwnedPlane() const {
  return mK1 < mP.dims.nk ? plane(mK1 - 1) : std::span<const float>();
}
std::span<float> AnnulusAdvectionDiffusion::lowerGhost() {
  return mK0 > 0 ? plane(mK0 - 1) : std::span<float>();
}
std::span<float> AnnulusAdvectionDiffusion::upperGhost() {
  return mK1 < mP.dims.nk ? plane(mK1) : std::span<float>();
}

std::span<const float> AnnulusAdvectionDiffusion::temperature() const {
  const grid::Dims zd = zoneDims();
  return {mT.data() + local(0, 0, mK0), static_cast<std::size_t>(zd.nodes())};
}

grid::Zone AnnulusAdvectionDiffusion::zone() const {
  std::vector<glm::dvec3> c(mZoneXyz.size() / 3);
  for (std::size_t n = 0; n < c.size(); ++n) c[n] = {mZoneXyz[3 * n], mZoneXyz[3 * n + 1], mZoneXyz[3 * n + 2]};
  return *grid::Zone::create("annulus", zoneDims(), std::move(c));
}

void AnnulusAdvectionDiffusion::step() {
  const auto& d = mP.dims;
  const double dt = mDt, kappa = mP.kappa, omega = mP.omega;
  const double idphi = 1.0 / mDphi, idr2 = 1.0 / (mDr * mDr), idz2 = 1.0 / (mDz * mDz);
  const std::int64_t si = 1, sj = d.ni, sk = d.ni * d.nj;
  for (std::int64_t k = mK0; k < mK1; ++k) {
    for (std::int64_t j = 0; j < d.nj; ++j) {
      const double r = mP.innerRadius + double(j) * mDr;
      // Radial faces: no flux through the walls.
      const double rm = j > 0 ? r - 0.5 * mDr : 0.0, rp = j + 1 < d.nj ? r + 0.5 * mDr : 0.0;
      const double iphi2 = 1.0 / (r * r * mDphi * mDphi);
      for (std::int64_t i = 0; i < d.ni; ++i) {
        const std::size_t n = local(i, j, k);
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
  // Ghost planes keep their values until the next exchange overwrites them.
  for (std::int64_t k : {mK0 - 1, mK1}) {
    if (k < mLo || k >= mHi) continue;
    auto from = plane(k);
    std::copy(from.begin(), from.end(), mNext.begin() + static_cast<std::ptrdiff_t>(local(0, 0, k)));
  }
  mT.swap(mNext);
  mTime += dt;
}

double AnnulusAdvectionDiffusion::heat() const {
  const auto& d = mP.dims;
  double sum = 0.0;
  for (std::int64_t k = mK0; k < mK1; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j) {
      const double r = mP.innerRadius + double(j) * mDr;
      for (std::int64_t i = 0; i < d.ni; ++i) sum += double(mT[local(i, j, k)]) * r;
    }
  return sum * mDphi * mDr * mDz;
}

void exchangeHalos(std::vector<AnnulusAdvectionDiffusion>& slabs) {
  for (std::size_t r = 0; r + 1 < slabs.size(); ++r) {
    auto up = slabs[r].lastOwnedPlane();
    auto down = slabs[r + 1].firstOwnedPlane();
    std::copy(up.begin(), up.end(), slabs[r + 1].lowerGhost().begin());
    std::copy(down.begin(), down.end(), slabs[r].upperGhost().begin());
  }
}

}  // namespace warpvis::insitu::example
