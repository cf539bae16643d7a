#include <warpvis/render/Surfaces.h>

#include "Format.h"

#include <charconv>
#include <cmath>

namespace warpvis::render {
namespace {

Error bad(const std::string& text, const std::string& why) {
  return makeError(ErrorCode::InvalidArgument, "surface '" + text + "': " + why);
}

std::optional<std::int64_t> integerOf(const std::string& s) {
  std::int64_t v = 0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || s.empty()) return std::nullopt;
  return v;
}

std::optional<double> numberOf(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}

const char* const kAxes = "ijk";

}  // namespace

Result<Surface> parseSurface(const std::string& text) {
  Surface s;
  std::string where = text, zone, color;
  if (auto c = where.find(':'); c != std::string::npos) {
    color = where.substr(c + 1);
    where.resize(c);
    if (color.empty()) return bad(text, "nothing after ':' (a colour: scalar or R,G,B)");
  }
  if (auto a = where.find('@'); a != std::string::npos) {
    zone = where.substr(a + 1);
    where.resize(a);
    auto z = integerOf(zone);
    if (!z || *z < 0 || *z > (1 << 30)) return bad(text, "'@" + zone + "' is not a zone index (a number ≥ 0)");
    s.zone = static_cast<std::size_t>(*z);
  }
  if (where == "boundary") {
    s.kind = SurfaceKind::Boundary;
    s.byScalar = false;
  } else if (where.size() >= 3 && where[1] == '=' && (where[0] == 'i' || where[0] == 'j' || where[0] == 'k')) {
    s.kind = SurfaceKind::Plane;
    s.axis = where[0] - 'i';
    auto index = integerOf(where.substr(2));
    if (!index || std::llabs(*index) > (std::int64_t{1} << 30)) {
      return bad(text, "'" + where.substr(2) + "' is not a node index (an integer; -1 is the last)");
    }
    s.index = *index;
  } else {
    return bad(text, "'" + where + "' is not boundary, i=N, j=N or k=N");
  }
  if (color == "scalar") {
    s.byScalar = true;
  } else if (!color.empty()) {
    glm::dvec3 rgb{};
    std::size_t start = 0;
    for (int c = 0; c < 3; ++c) {
      const std::size_t comma = color.find(',', start);
      if ((c < 2) != (comma != std::string::npos)) return bad(text, "colour '" + color + "' is not scalar or R,G,B");
      auto v = numberOf(color.substr(start, c < 2 ? comma - start : std::string::npos));
      if (!v || *v < 0.0 || *v > 1.0) return bad(text, "colour '" + color + "': components are numbers in 0..1");
      rgb[c] = *v;
      start = comma + 1;
    }
    s.byScalar = false;
    s.color = rgb;
  }
  return s;
}

std::string toString(const Surface& s) {
  std::string t = s.kind == SurfaceKind::Boundary ? std::string("boundary")
                                                  : std::string(1, kAxes[s.axis]) + "=" + std::to_string(s.index);
  if (s.zone) t += "@" + std::to_string(*s.zone);
  const bool defaultColor = s.kind == SurfaceKind::Plane ? s.byScalar : (!s.byScalar && s.color == Surface{}.color);
  if (!defaultColor) {
    t += s.byScalar ? std::string(":scalar")
                    : ":" + detail::num(s.color.r) + "," + detail::num(s.color.g) + "," + detail::num(s.color.b);
  }
  return t;
}

Result<std::int64_t> planeIndex(const Surface& s, const grid::Dims& dims) {
  const std::int64_t n = s.axis == 0 ? dims.ni : (s.axis == 1 ? dims.nj : dims.nk);
  const std::int64_t i = s.index < 0 ? n + s.index : s.index;
  if (i >= 0 && i < n) return i;
  return makeError(ErrorCode::InvalidArgument, std::string("the zone has nodes ") + kAxes[s.axis] + " = 0.." +
                                                   std::to_string(n - 1) + " (or -" + std::to_string(n) + "..-1)");
}

Result<void> checkSurfaceInZone(const Surface& s, std::size_t n, std::size_t zone, const grid::Dims& dims) {
  if (s.kind != SurfaceKind::Plane) return {};
  if (auto i = planeIndex(s, dims); !i) {
    return makeError(ErrorCode::InvalidArgument, "scene.surfaces[" + std::to_string(n) + "] '" + toString(s) +
                                                     "': zone " + std::to_string(zone) + ": " + i.error().message);
  }
  return {};
}

Result<void> checkSurfaces(const std::vector<Surface>& surfaces, const std::vector<grid::Dims>& zoneDims) {
  for (std::size_t n = 0; n < surfaces.size(); ++n) {
    const Surface& s = surfaces[n];
    const std::string where = "scene.surfaces[" + std::to_string(n) + "] '" + toString(s) + "': ";
    if (s.zone && *s.zone >= zoneDims.size()) {
      return makeError(ErrorCode::NotFound,
                       where + "zone " + std::to_string(*s.zone) +
                           (zoneDims.empty() ? std::string(": the dataset has no zones")
                                             : " is outside 0.." + std::to_string(zoneDims.size() - 1)));
    }
    for (std::size_t z = 0; z < zoneDims.size(); ++z) {
      if (s.zone && *s.zone != z) continue;
      if (auto ok = checkSurfaceInZone(s, n, z, zoneDims[z]); !ok) return ok;
    }
  }
  return {};
}

}  // namespace warpvis::render
