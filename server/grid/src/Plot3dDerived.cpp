#include <warpvis/grid/Plot3dDerived.h>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <cmath>

namespace warpvis::grid::plot3d {
namespace {

constexpr std::pair<Quantity, const char*> kNames[] = {
    {Quantity::Density, "density"},
    {Quantity::MomentumX, "momentum-x"},
    {Quantity::MomentumY, "momentum-y"},
    {Quantity::MomentumZ, "momentum-z"},
    {Quantity::Energy, "energy"},
    {Quantity::Pressure, "pressure"},
    {Quantity::Temperature, "temperature"},
    {Quantity::MachNumber, "mach"},
    {Quantity::VelocityMagnitude, "velocity-magnitude"},
    {Quantity::VorticityMagnitude, "vorticity-magnitude"},
};

// Derivative of `f` along one index axis at node index `i` of `n`: central inside, one-sided
// at the first and last node. `at(k)` gives the value at index k along the axis.
template <class T, class At>
T axisDerivative(std::int64_t i, std::int64_t n, At&& at) {
  if (i == 0) return at(1) - at(0);
  if (i == n - 1) return at(n - 1) - at(n - 2);
  return (at(i + 1) - at(i - 1)) * 0.5;
}

Error nodeError(const Zone& zone, std::int64_t node, const std::string& what) {
  return makeError(ErrorCode::BadData, zone.name() + ": node " + std::to_string(node) + " " + what);
}

}  // namespace

std::optional<Quantity> parseQuantity(std::string_view name) {
  for (const auto& [q, n] : kNames)
    if (name == n) return q;
  return std::nullopt;
}

const char* toString(Quantity q) {
  for (const auto& [k, n] : kNames)
    if (k == q) return n;
  return "?";
}

std::vector<Quantity> allQuantities() {
  std::vector<Quantity> out;
  for (const auto& [q, n] : kNames) out.push_back(q);
  return out;
}

Result<std::vector<double>> derive(const SolutionBlock& block, const Zone& zone, Quantity quantity,
                                   const GasModel& gas) {
  if (block.dims != zone.dims()) {
    return makeError(ErrorCode::InvalidArgument, "solution block " + block.dims.toString() + " does not match zone '" +
                                                     zone.name() + "' " + zone.dims().toString());
  }
  const auto n = static_cast<size_t>(block.dims.nodes());
  const auto& [rho, mx, my, mz, energy] = block.q;
  switch (quantity) {
    case Quantity::Density: return rho;
    case Quantity::MomentumX: return mx;
    case Quantity::MomentumY: return my;
    case Quantity::MomentumZ: return mz;
    case Quantity::Energy: return energy;
    default: break;
  }
  std::vector<glm::dvec3> velocity(n);
  for (size_t i = 0; i < n; ++i) {
    if (!(rho[i] > 0.0))
      return nodeError(zone, static_cast<std::int64_t>(i), "has density " + std::to_string(rho[i]) + " ≤ 0");
    velocity[i] = glm::dvec3(mx[i], my[i], mz[i]) / rho[i];
  }
  std::vector<double> out(n);
  if (quantity == Quantity::VelocityMagnitude) {
    for (size_t i = 0; i < n; ++i) out[i] = glm::length(velocity[i]);
    return out;
  }
  if (quantity == Quantity::VorticityMagnitude) {
    const Dims& d = block.dims;
    // Nodes where the grid collapses (a degenerate edge: the Jacobian is singular) have no
    // derivative of their own; they take the mean of their regular face neighbours below.
    std::vector<char> singular(n, 0);
    for (std::int64_t k = 0; k < d.nk; ++k)
      for (std::int64_t j = 0; j < d.nj; ++j)
        for (std::int64_t i = 0; i < d.ni; ++i) {
          const auto node = static_cast<size_t>(d.index(i, j, k));
          auto dAlong = [&](const auto& field, int axis) {
            using T = std::decay_t<decltype(field[0])>;
            if (axis == 0)
              return axisDerivative<T>(i, d.ni,
                                       [&](std::int64_t a) { return field[static_cast<size_t>(d.index(a, j, k))]; });
            if (axis == 1)
              return axisDerivative<T>(j, d.nj,
                                       [&](std::int64_t a) { return field[static_cast<size_t>(d.index(i, a, k))]; });
            return axisDerivative<T>(k, d.nk,
                                     [&](std::int64_t a) { return field[static_cast<size_t>(d.index(i, j, a))]; });
          };
          // Columns: ∂x/∂i, ∂x/∂j, ∂x/∂k (the map's Jacobian) and ∂u/∂i, ∂u/∂j, ∂u/∂k.
          const glm::dmat3 jac(dAlong(zone.coords(), 0), dAlong(zone.coords(), 1), dAlong(zone.coords(), 2));
          const glm::dmat3 du(dAlong(velocity, 0), dAlong(velocity, 1), dAlong(velocity, 2));
          // Singular relative to the columns' lengths, so the test does not depend on units.
          const double scale = glm::length(jac[0]) * glm::length(jac[1]) * glm::length(jac[2]);
          if (!(std::abs(glm::determinant(jac)) > 1e-12 * scale)) {
            singular[node] = 1;
            continue;
          }
          const glm::dmat3 grad = du * glm::inverse(jac);  // grad[c][r] = ∂u_r/∂x_c
          const glm::dvec3 curl(grad[1][2] - grad[2][1], grad[2][0] - grad[0][2], grad[0][1] - grad[1][0]);
          out[node] = glm::length(curl);
        }
    for (std::int64_t k = 0; k < d.nk; ++k)
      for (std::int64_t j = 0; j < d.nj; ++j)
        for (std::int64_t i = 0; i < d.ni; ++i) {
          const auto node = static_cast<size_t>(d.index(i, j, k));
          if (!singular[node]) continue;
          double sum = 0.0;
          int count = 0;
          const std::int64_t nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                         {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
          for (const auto& q : nb) {
            if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= d.ni || q[1] >= d.nj || q[2] >= d.nk) continue;
            const auto m = static_cast<size_t>(d.index(q[0], q[1], q[2]));
            if (singular[m]) continue;
            sum += out[m];
            ++count;
          }
          if (count == 0) {
            return nodeError(zone, static_cast<std::int64_t>(node),
                             "and all its neighbours have a singular grid Jacobian; vorticity is undefined");
          }
          out[node] = sum / count;
        }
    return out;
  }
  for (size_t i = 0; i < n; ++i) {
    const double kinetic = 0.5 * rho[i] * glm::dot(velocity[i], velocity[i]);
    const double p = (gas.gamma - 1.0) * (energy[i] - kinetic);
    switch (quantity) {
      case Quantity::Pressure: out[i] = p; break;
      case Quantity::Temperature: out[i] = p / (rho[i] * gas.gasConstant); break;
      case Quantity::MachNumber: {
        const double c2 = gas.gamma * p / rho[i];
        // Negative pressure (E below the kinetic energy) has no speed of sound: report NaN so
        // the range shows it rather than inventing a number.
        out[i] = c2 > 0.0 ? glm::length(velocity[i]) / std::sqrt(c2) : std::nan("");
        break;
      }
      default: break;
    }
  }
  return out;
}

}  // namespace warpvis::grid::plot3d
