#pragma once
// warpvis's own container for simulation output that has no standard format: a JSON descriptor
// next to raw binary files (one coordinates file per zone, one scalar file per zone, field and
// time step). The descriptor states dtype, endianness and layout, so nothing is guessed:
//
// {
//   "format": "warpvis-raw", "version": 1, "name": "demo",
//   "zones": [{"name": "shell", "dims": [64, 48, 32],
//              "coordinates": {"file": "shell.xyz", "dtype": "float64", "endian": "little",
//                              "layout": "interleaved"}}],
//   "fields": [{"name": "density", "dtype": "float32", "endian": "little",
//               "steps": [{"time": 0.0, "files": ["density.0000.shell.f32"]}]}]
// }
//
// "layout" is "interleaved" (x y z per node) or "planar" (all x, then all y, then all z, as
// PLOT3D). File names are relative to the descriptor and may not leave its folder.

#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/grid/FileGuard.h>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace warpvis::grid {

enum class DType { Float32, Float64 };
enum class Endian { Little, Big };
enum class CoordLayout { Interleaved, Planar };

struct RawArrayDesc {
  std::string file;
  DType dtype = DType::Float32;
  Endian endian = Endian::Little;
};

struct RawZoneDesc {
  std::string name;
  Dims dims;
  RawArrayDesc coordinates;
  CoordLayout layout = CoordLayout::Interleaved;
};

struct RawStepDesc {
  double time = 0.0;
  std::vector<std::string> files;  // one per zone, in zone order
};

struct RawFieldDesc {
  std::string name;
  DType dtype = DType::Float32;
  Endian endian = Endian::Little;
  std::vector<RawStepDesc> steps;
};

struct RawDatasetDesc {
  std::string name;
  std::vector<RawZoneDesc> zones;
  std::vector<RawFieldDesc> fields;
};

struct ReadLimits {
  std::int64_t maxBytesPerArray = std::int64_t{8} << 30;  // refuse arrays over 8 GiB by default
  FileGuard guard = {};                                   // asked before every grid and step file is read or mapped
};

// A step file mapped read-only into memory: float32 values of the host's byte order used in
// place, with no copy and no conversion (the zero-copy path for streaming time steps).
class MappedFloats {
 public:
  MappedFloats() = default;
  MappedFloats(MappedFloats&& o) noexcept;
  MappedFloats& operator=(MappedFloats&& o) noexcept;
  MappedFloats(const MappedFloats&) = delete;
  MappedFloats& operator=(const MappedFloats&) = delete;
  ~MappedFloats();

  std::span<const float> values() const { return {static_cast<const float*>(mData), mCount}; }

 private:
  friend class RawDataset;
  void* mData = nullptr;
  std::size_t mBytes = 0;
  std::size_t mCount = 0;
};

// A descriptor opened from disk, with its folder for resolving file names.
class RawDataset {
 public:
  // Parses and validates the descriptor (names, dims, dtypes, that steps name one file per zone,
  // that times increase); does not read the arrays yet.
  static Result<RawDataset> open(const std::filesystem::path& descriptor, ReadLimits limits = {});

  const RawDatasetDesc& desc() const { return mDesc; }
  const std::filesystem::path& folder() const { return mFolder; }

  // Reads a zone's coordinates; errors name the file and the expected byte count.
  Result<Zone> readZone(size_t zone) const;
  // Reads one field's step for one zone, converted to float32 (no silent narrowing: a float64
  // value outside float range is an error naming its index).
  Result<std::vector<float>> readStep(size_t field, size_t step, size_t zone) const;
  // Maps the same step without copying; only float32 files in the host's byte order can be used
  // in place (others: an InvalidArgument error saying to use readStep, which converts).
  Result<MappedFloats> mapStep(size_t field, size_t step, size_t zone) const;

 private:
  RawDatasetDesc mDesc;
  std::filesystem::path mFolder;
  ReadLimits mLimits;
};

// Writes a descriptor and its arrays (float64 little-endian interleaved coordinates, float32
// little-endian scalars). `steps[f][s][z]` holds field f, step s, zone z.
Result<void> writeRawDataset(const std::filesystem::path& descriptor, const std::string& name,
                             const std::vector<Zone>& zones, const std::vector<std::string>& fieldNames,
                             const std::vector<double>& times,
                             const std::vector<std::vector<std::vector<std::vector<float>>>>& steps);

}  // namespace warpvis::grid
