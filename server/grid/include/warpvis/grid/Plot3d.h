#pragma once
// PLOT3D files: grid (.x/.xyz/.bin), solution (.q) and function (.f) files, single and
// multi-block, C binary (no record markers), Fortran unformatted (record markers) and ASCII,
// little and big endian, float32 and float64, with or without iblank, OVERFLOW-style Q records,
// and zero padding after the last array. Whatever the file determines is detected; what it does
// not (or what the user knows better) is forced through FormatHints.
//
// 2D files are recognised and refused: warpvis renders volumes.

#include <warpvis/grid/CurvilinearGrid.h>
#include <warpvis/grid/FileGuard.h>

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace warpvis::grid::plot3d {

enum class Encoding { CBinary, Fortran, Ascii };

struct Format {
  Encoding encoding = Encoding::CBinary;
  bool bigEndian = false;
  int realBytes = 4;  // 4 (float32) or 8 (float64); ASCII files report 8
  bool multiBlock = false;
  bool iblank = false;    // grid files only
  bool overflow = false;  // Q files only: OVERFLOW's (nq, nqc) header and freestream record
  std::string toString() const;
};

// What the user forces; every unset field is detected from the file.
struct FormatHints {
  std::optional<Encoding> encoding;
  std::optional<bool> bigEndian;
  std::optional<int> realBytes;
  std::optional<bool> multiBlock;
  std::optional<bool> iblank;
};

struct Options {
  FormatHints hints;
  std::int64_t maxFileBytes = std::int64_t{16} << 30;  // refuse files over 16 GiB by default
  FileGuard guard = {};                                // asked before every file is read
};

struct GridFile {
  Format format;
  std::vector<Zone> zones;  // named "block0", "block1", …
};

Result<GridFile> readGrid(const std::filesystem::path& path, const Options& options = {});

struct Freestream {
  double mach = 0, alpha = 0, reynolds = 0, time = 0;
};

// The five conserved variables per block: density, x/y/z momentum, stagnation energy per unit
// volume, each with i fastest. Kept in double: nothing is narrowed until upload.
struct SolutionBlock {
  Dims dims;
  Freestream freestream;
  std::array<std::vector<double>, 5> q;
};

struct SolutionFile {
  Format format;
  std::vector<SolutionBlock> blocks;
};

// Reads a Q file whose block dims must match `grid` (an error names the block otherwise).
Result<SolutionFile> readSolution(const std::filesystem::path& path, std::span<const Zone> grid,
                                  const Options& options = {});

struct FunctionBlock {
  Dims dims;
  std::vector<std::vector<double>> variables;
};

struct FunctionFile {
  Format format;
  std::vector<FunctionBlock> blocks;
};

Result<FunctionFile> readFunction(const std::filesystem::path& path, std::span<const Zone> grid,
                                  const Options& options = {});

}  // namespace warpvis::grid::plot3d
