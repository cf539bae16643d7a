#pragma once
// Scalars derived from PLOT3D's conserved variables (density ρ, momentum ρu, stagnation energy
// per unit volume E), as VTK/ParaView users pick them, for a calorically perfect gas:
//   u = ρu/ρ,  p = (γ-1)(E - ½ρ|u|²),  T = p/(ρR),  M = |u| / sqrt(γp/ρ),  ω = ∇×u.
// Vorticity needs ∂u/∂x on the curvilinear grid: index-space differences (central inside,
// one-sided on the faces) through the inverse Jacobian of the grid's map at each node.

#include <warpvis/grid/Plot3d.h>

#include <optional>
#include <string_view>
#include <vector>

namespace warpvis::grid::plot3d {

enum class Quantity {
  Density,
  MomentumX,
  MomentumY,
  MomentumZ,
  Energy,
  Pressure,
  Temperature,
  MachNumber,
  VelocityMagnitude,
  VorticityMagnitude,
};

// "density", "momentum-x", "momentum-y", "momentum-z", "energy", "pressure", "temperature",
// "mach", "velocity-magnitude", "vorticity-magnitude".
std::optional<Quantity> parseQuantity(std::string_view name);
const char* toString(Quantity q);
std::vector<Quantity> allQuantities();

struct GasModel {
  double gamma = 1.4;
  double gasConstant = 1.0;  // R in T = p/(ρR); VTK's default
};

// The quantity at every node of `block` (i fastest). Fails when the block and zone disagree, or
// when a node has ρ ≤ 0 (velocity undefined) or a non-positive Jacobian (vorticity undefined)
// and the quantity needs it; the error names the node.
Result<std::vector<double>> derive(const SolutionBlock& block, const Zone& zone, Quantity quantity,
                                   const GasModel& gas = {});

}  // namespace warpvis::grid::plot3d
