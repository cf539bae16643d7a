#include <warpvis/warp/WarpVti.h>

#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace warpvis::warp {
namespace {

static_assert(std::endian::native == std::endian::little, "the .vti writer declares LittleEndian data");

struct Array {
  std::string name, type;
  std::string bytes;  // raw little-endian values
};

template <class T>
void append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

Result<void> writeVti(const std::filesystem::path& path, const Warp& warp, const WarpTexture& texture,
                      const std::vector<float>* localError) {
  const std::size_t n = warp.str.size();
  if (localError && localError->size() != n) {
    return makeError(ErrorCode::InvalidArgument, "local error has " + std::to_string(localError->size()) +
                                                     " values for " + std::to_string(n) + " voxels");
  }
  std::vector<Array> arrays = {{"s", "Float32", {}},
                               {"t", "Float32", {}},
                               {"r", "Float32", {}},
                               {"stencil", "UInt8", {}},
                               {"class", "UInt8", {}}};
  if (localError) arrays.push_back({"localError", "Float32", {}});
  for (std::size_t v = 0; v < n; ++v) {
    const glm::dvec3 str = texture.decode(v);
    for (int a = 0; a < 3; ++a) append(arrays[size_t(a)].bytes, static_cast<float>(str[a]));
    append(arrays[3].bytes, static_cast<std::uint8_t>(texture.stencil(v) > 0.5 ? 1 : 0));
    append(arrays[4].bytes, static_cast<std::uint8_t>(warp.cls[v]));
    if (localError) append(arrays[5].bytes, (*localError)[v]);
  }
  const glm::dvec3 h = warp.voxelSize();
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <ImageData WholeExtent=\"0 " << warp.res.nx - 1 << " 0 " << warp.res.ny - 1 << " 0 " << warp.res.nz - 1
      << "\" Origin=\"" << warp.box.lo.x << " " << warp.box.lo.y << " " << warp.box.lo.z << "\" Spacing=\"" << h.x
      << " " << h.y << " " << h.z << "\">\n"
      << "    <Piece Extent=\"0 " << warp.res.nx - 1 << " 0 " << warp.res.ny - 1 << " 0 " << warp.res.nz - 1 << "\">\n"
      << "      <PointData Scalars=\"class\">\n";
  std::uint64_t offset = 0;
  for (const Array& a : arrays) {
    xml << "        <DataArray type=\"" << a.type << "\" Name=\"" << a.name << "\" format=\"appended\" offset=\""
        << offset << "\"/>\n";
    offset += sizeof(std::uint64_t) + a.bytes.size();
  }
  xml << "      </PointData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _";
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    const std::string head = xml.str();
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    for (const Array& a : arrays) {
      const std::uint64_t size = a.bytes.size();
      out.write(reinterpret_cast<const char*>(&size), sizeof size);
      out.write(a.bytes.data(), static_cast<std::streamsize>(a.bytes.size()));
    }
    out << "\n  </AppendedData>\n</VTKFile>\n";
    if (!out) return makeError(ErrorCode::Internal, tmp.string() + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return makeError(ErrorCode::Internal, path.string() + ": rename failed (" + ec.message() + ")");
  return {};
}

}  // namespace warpvis::warp
