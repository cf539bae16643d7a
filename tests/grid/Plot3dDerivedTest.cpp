#include <warpvis/grid/Plot3dDerived.h>
#include <warpvis/grid/Synthetic.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace warpvis::grid::plot3d {
namespace {

// Rigid rotation about z with angular velocity Ω on a sheared (affine) grid: u = (-Ωy, Ωx, 0),
// so |ω| = 2Ω exactly, and finite differences of a linear field are exact on an affine grid.
// ρ, p are chosen, and E follows from them: E = p/(γ-1) + ½ρ|u|².
struct RotatingFlow {
  double omega = 0.75, rho = 1.6, p = 2.5;
  GasModel gas{1.4, 2.0};
};

glm::dvec3 rotation(const RotatingFlow& f, const glm::dvec3& x) {
  return {-f.omega * x.y, f.omega * x.x, 0.0};
}

template <class Velocity>
SolutionBlock makeFlow(const Zone& z, const RotatingFlow& f, Velocity&& velocity) {
  SolutionBlock b;
  b.dims = z.dims();
  for (auto& a : b.q) a.resize(z.coords().size());
  for (size_t n = 0; n < z.coords().size(); ++n) {
    const glm::dvec3& x = z.coords()[n];
    const glm::dvec3 u = velocity(x);
    b.q[0][n] = f.rho;
    b.q[1][n] = f.rho * u.x;
    b.q[2][n] = f.rho * u.y;
    b.q[3][n] = f.rho * u.z;
    b.q[4][n] = f.p / (f.gas.gamma - 1.0) + 0.5 * f.rho * glm::dot(u, u);
  }
  return b;
}

TEST(Plot3dDerivedTest, QuantitiesOfARigidRotation) {
  ShearedBoxParams p;
  p.dims = {6, 5, 4};
  p.origin = {0.5, -1.0, 0.0};
  p.spacing = {0.3, 0.2, 0.5};
  auto zone = makeShearedBox(p);
  ASSERT_TRUE(zone);
  const RotatingFlow f;
  const SolutionBlock b = makeFlow(*zone, f, [&](const glm::dvec3& x) { return rotation(f, x); });

  auto vort = derive(b, *zone, Quantity::VorticityMagnitude, f.gas);
  ASSERT_TRUE(vort) << vort.error().message;
  for (double w : *vort) EXPECT_NEAR(w, 2.0 * f.omega, 1e-12);

  auto pressure = derive(b, *zone, Quantity::Pressure, f.gas);
  auto temperature = derive(b, *zone, Quantity::Temperature, f.gas);
  auto mach = derive(b, *zone, Quantity::MachNumber, f.gas);
  auto speed = derive(b, *zone, Quantity::VelocityMagnitude, f.gas);
  ASSERT_TRUE(pressure && temperature && mach && speed);
  for (size_t n = 0; n < zone->coords().size(); ++n) {
    const glm::dvec3& x = zone->coords()[n];
    const double s = f.omega * std::hypot(x.x, x.y);
    EXPECT_NEAR((*pressure)[n], f.p, 1e-12);
    EXPECT_NEAR((*temperature)[n], f.p / (f.rho * f.gas.gasConstant), 1e-12);
    EXPECT_NEAR((*speed)[n], s, 1e-12);
    EXPECT_NEAR((*mach)[n], s / std::sqrt(f.gas.gamma * f.p / f.rho), 1e-12);
  }
  auto density = derive(b, *zone, Quantity::Density, f.gas);
  ASSERT_TRUE(density);
  EXPECT_EQ(*density, b.q[0]);
}

TEST(Plot3dDerivedTest, VorticityIsExactForLinearFlowOnACurvedGrid) {
  // The same central differences give both ∂u/∂(ijk) and the Jacobian ∂x/∂(ijk), so a velocity
  // linear in x is differentiated exactly even on the curved, stretched shell sector.
  auto zone = makeShellSector({Dims{9, 8, 7}});
  ASSERT_TRUE(zone);
  const RotatingFlow f;
  auto w = derive(makeFlow(*zone, f, [&](const glm::dvec3& x) { return rotation(f, x); }), *zone,
                  Quantity::VorticityMagnitude, f.gas);
  ASSERT_TRUE(w) << w.error().message;
  for (double v : *w) EXPECT_NEAR(v, 2.0 * f.omega, 1e-11);
}

TEST(Plot3dDerivedTest, VorticityOfNonlinearFlowConvergesAtSecondOrder) {
  // u = (0, 0, sin x) has ω = (0, -cos x, 0): |ω| = |cos x|. Central differences are second-order
  // accurate, so the interior error falls about 4x when the grid is refined 2x.
  auto maxError = [](std::int64_t n) {
    ShellSectorParams p;
    p.dims = {n, n, n};
    p.radialRatio = 1.0;
    auto zone = makeShellSector(p);
    const RotatingFlow f;
    auto w = derive(makeFlow(*zone, f, [](const glm::dvec3& x) { return glm::dvec3(0.0, 0.0, std::sin(x.x)); }), *zone,
                    Quantity::VorticityMagnitude, f.gas);
    double err = 0;
    const Dims d = zone->dims();
    for (std::int64_t k = 1; k < d.nk - 1; ++k)
      for (std::int64_t j = 1; j < d.nj - 1; ++j)
        for (std::int64_t i = 1; i < d.ni - 1; ++i) {
          const size_t node = size_t(d.index(i, j, k));
          err = std::max(err, std::abs((*w)[node] - std::abs(std::cos(zone->coords()[node].x))));
        }
    return err;
  };
  const double coarse = maxError(33), fine = maxError(65);  // measured: 0.052 -> 0.014
  EXPECT_LT(fine, coarse / 3.0) << coarse << " -> " << fine;
  EXPECT_GT(fine, coarse / 5.0) << coarse << " -> " << fine;  // and no faster: it is second order
}

TEST(Plot3dDerivedTest, NonPositiveDensityIsNamed) {
  auto zone = makeShearedBox({Dims{2, 2, 2}});
  ASSERT_TRUE(zone);
  SolutionBlock b = makeFlow(*zone, {}, [](const glm::dvec3&) { return glm::dvec3(1.0); });
  b.q[0][5] = 0.0;
  auto m = derive(b, *zone, Quantity::MachNumber);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("node 5 has density"), std::string::npos) << m.error().message;
}

TEST(Plot3dDerivedTest, NamesRoundTrip) {
  for (Quantity q : allQuantities()) EXPECT_EQ(parseQuantity(toString(q)), q);
  EXPECT_FALSE(parseQuantity("entropy"));
}

}  // namespace
}  // namespace warpvis::grid::plot3d

namespace warpvis::grid::plot3d {
namespace {

TEST(Plot3dDerivedTest, CollapsedNodesTakeTheirNeighboursVorticity) {
  // A box whose i = 0 face is pinched to one line in j (all j share the coordinates of j = 0
  // there): the Jacobian is singular on that face, as on the Blunt Fin's degenerate edge.
  ShearedBoxParams p;
  p.dims = {5, 4, 3};
  p.shearXY = 0.0;
  p.shearXZ = 0.0;
  auto box = makeShearedBox(p);
  ASSERT_TRUE(box);
  std::vector<glm::dvec3> c = box->coords();
  const Dims d = box->dims();
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j) c[size_t(d.index(0, j, k))] = c[size_t(d.index(0, 0, k))];
  auto pinched = Zone::create("pinched", d, c);
  ASSERT_TRUE(pinched);
  const RotatingFlow f;
  auto w = derive(makeFlow(*pinched, f, [&](const glm::dvec3& x) { return rotation(f, x); }), *pinched,
                  Quantity::VorticityMagnitude, f.gas);
  ASSERT_TRUE(w) << w.error().message;
  for (std::int64_t k = 0; k < d.nk; ++k)
    for (std::int64_t j = 0; j < d.nj; ++j)
      for (std::int64_t i = 0; i < d.ni; ++i) {
        const double v = (*w)[size_t(d.index(i, j, k))];
        EXPECT_TRUE(std::isfinite(v)) << i << "," << j << "," << k;
        // Away from the pinched face (i ≥ 2, whose stencils avoid it) the value is exact.
        if (i >= 2) {
          EXPECT_NEAR(v, 2.0 * f.omega, 1e-12) << i << "," << j << "," << k;
        }
      }
}

}  // namespace
}  // namespace warpvis::grid::plot3d
