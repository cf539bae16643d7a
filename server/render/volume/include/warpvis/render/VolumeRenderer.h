#pragma once
// The GPU volume renderer on the current EGL/GL context: warp-texture ray casting, the paper's
// view-aligned slicing, and ray casting of a resampled regular grid, into an offscreen FBO read
// back through a pixel-buffer object.
//
// Textures follow the data's life: the warp is uploaded once per zone and precision and kept;
// the scalar texture is allocated once per zone and replaced with glTexSubImage3D per time step;
// the transfer-function table is rebuilt only when the function, the step length or the mode's
// opacity convention changes. All calls must be made on the thread that owns the context.

#include <warpvis/grid/ZonePiece.h>
#include <warpvis/image/Image.h>
#include <warpvis/render/Resampler.h>
#include <warpvis/render/ScalarUpload.h>
#include <warpvis/render/Scene.h>
#include <warpvis/render/ShaderVariants.h>
#include <warpvis/warp/WarpTexture.h>

#include <glm/mat4x4.hpp>

#include <memory>
#include <optional>
#include <span>
#include <string>

namespace warpvis::render {

struct RenderStats {
  std::string variant;           // the shader variant's key
  double uploadSeconds = 0.0;    // textures (re)uploaded for this frame
  double drawSeconds = 0.0;      // the draw, to glFinish
  double readbackSeconds = 0.0;  // PBO readback and row flip
  std::uint64_t samples = 0;     // sample() calls, only when counting samples
  bool compiled = false;         // a variant was compiled for this frame
};

struct Frame {
  image::Image image;
  RenderStats stats;
};

struct RendererOptions {
  int tableEntries = 4096;    // transfer-function texels
  bool countSamples = false;  // compile the sample counter in (benchmarks)
  int threads = 0;            // CPU threads for resampling
  // Diagnostics (and the paper's Figure 3 test): leave the stencil test out even where the grid
  // has exterior voxels, to show what it removes.
  bool withoutStencil = false;
  // Empty-space skipping for raycast (RAY_BOUNDS): same image, fewer samples. Off: march the box.
  bool skipEmptySpace = true;
  // Compiled shader variants, shared by every renderer on one context (a daemon's datasets):
  // a variant is compiled once per context, not once per renderer. Null: the renderer's own.
  std::shared_ptr<ProgramCache> programs = nullptr;
};

// Where a rendered zone comes from: its dataset zone and its nodes there (a seam piece is part
// of one). Scenes name surfaces in dataset zones and their node indices.
struct ZoneOrigin {
  std::size_t datasetZone = 0;
  grid::NodeRange range;
};

// One zone of a multi-zone volume: its geometry and the warp built for it.
struct ZoneVolume {
  std::shared_ptr<const grid::Zone> zone;
  std::shared_ptr<const warp::Warp> warp;
  std::optional<ZoneOrigin> origin = std::nullopt;  // absent: dataset zone = its index, all of its nodes
};

// GPU memory a zone holds in the atlases (texels of its own box; the atlases' packing slack is
// in the totals only).
struct ZoneGpuBytes {
  std::size_t warp = 0, scalar = 0, rank = 0;
};
struct GpuMemory {
  std::vector<ZoneGpuBytes> zones;
  std::size_t warpAtlas = 0, scalarAtlas = 0, rankAtlas = 0, lookup = 0;  // bytes allocated
};

class VolumeRenderer {
 public:
  // Needs a current GL 4.5 context.
  static Result<std::unique_ptr<VolumeRenderer>> create(const RendererOptions& options = {});
  ~VolumeRenderer();
  VolumeRenderer(const VolumeRenderer&) = delete;
  VolumeRenderer& operator=(const VolumeRenderer&) = delete;

  // The zone and its warp; replaces textures of a previous zone. The warp must have been built
  // for this zone.
  Result<void> setVolume(std::shared_ptr<const grid::Zone> zone, std::shared_ptr<const warp::Warp> warp);

  // Several zones rendered together in one pass (MULTI_ZONE): each zone's warp and scalars in
  // texture atlases, a lookup grid of the zones each part of the dataset box can hold, and the
  // overlap rule of warp/ZoneRule.h where zones overlap. One zone is setVolume(zone, warp).
  // The scene's `zones` picks the visible ones (empty: all); the camera and the automatic
  // distances follow the box of all zones. Fails naming the zone whose warp does not match it,
  // a zone with a flat box, and zones that do not fit the GPU's largest 3D texture.
  Result<void> setVolumes(std::vector<ZoneVolume> zones);
  std::size_t zoneCount() const;

  // One time step's node scalars of zone `zone` (of setVolumes); each visible zone needs its
  // values before render(). float32 or unorm16 (one range over the visible zones).
  Result<void> setScalars(std::size_t zone, std::span<const float> values, std::uint64_t step);
  // A prepared step of zone `zone` (stream/Quantize.h), uploaded into its atlas region now; no
  // copy is kept. The visible zones' uploads must share format and decode (prepare them as one
  // step: one range over all of them) and come all prepared or all as float values.
  Result<void> setScalars(std::size_t zone, const ScalarUpload& upload);

  GpuMemory gpuMemory() const;

  // One time step's node scalars (one per node, i fastest); `step` identifies it so the same
  // step is not uploaded twice. NaN values render transparent (float32 scalar storage). The
  // scene's scalarPrecision picks the texture format; the upload happens at render().
  Result<void> setScalars(std::span<const float> values, std::uint64_t step);

  // A prepared step (playback): uploaded now, through a pixel-unpack buffer (a ring of two,
  // orphaned per upload so the copy does not wait for the previous upload) with glTexSubImage3D
  // into the scalar texture, whose storage (R8, R16 or R32F) is kept while format and dims stay.
  // Its format overrides the scene's scalarPrecision. Raycast and slice modes only: resampled
  // mode resamples float values on the CPU and needs setScalars(values).
  Result<void> setScalars(const ScalarUpload& upload);

  // Uploads since creation or the last resetCounters(): a playback of N steps of a fixed grid
  // shows one warp upload and N scalar uploads.
  const UploadCounters& counters() const { return mCounters; }
  void resetCounters() { mCounters = {}; }

  // Renders a scene (raycast, slice or resampled; reference is the CPU renderer's job). The scene
  // is resolved against the zone's box and validated against `limits` first. With `band`, only
  // those rows are drawn (every pass scissored to them) and read back: an image of the scene's
  // width and band.rows rows whose pixels are exactly the whole frame's there.
  Result<Frame> render(const Scene& scene, const SceneLimits& limits = {}, std::optional<RowBand> band = {});

  // The features render() would compile for this scene.
  ShaderFeatures featuresFor(const Scene& scene) const;
  const ProgramCache& programs() const { return *mPrograms; }

 private:
  VolumeRenderer() = default;
  struct Gpu;
  Result<void> ensureWarp(warp::Storage precision);
  Result<void> ensureScalars(ScalarFormat format);
  Result<void> uploadScalarTexels(ScalarFormat format, const void* texels, std::size_t bytes);
  void ensureScalarAtlas(ScalarFormat format);  // multi-zone: the atlas's storage in `format`
  Result<void> uploadZoneTexels(std::size_t zone, ScalarFormat format, const void* texels, std::size_t bytes);
  Result<void> ensureResampled(int longestSide);
  Result<void> ensureTable(const Scene& scene, bool precorrected);
  Result<void> ensureTargets(int width, int height, bool accumulation);
  struct MultiZone;
  // Forgets the current volume's textures and steps (keepScalarStorage: the scalar texture's
  // storage stays, for a moving grid of unchanged dims).
  void clearVolumeState(bool keepScalarStorage);
  Result<void> prepareZones(const Scene& scene);
  Result<void> ensureZoneTextures(const Scene& scene, const ShaderFeatures& features);
  void setZoneUniforms(GLuint program) const;
  Result<void> drawRayBounds(const Scene& scene, const glm::mat4& viewProjection, const glm::vec3& eye,
                             const glm::vec3& forward);

  // The program of a pass that puts what the volume composites over (the background, the
  // surfaces) on screen (Pass::Background, Pass::Resolve), its background uniforms set.
  Result<GLuint> underProgram(Pass pass, const Scene& scene, bool surfaces);

  // The surface pass (SurfaceMesh.h): the mesh of the scene's surfaces and outline over the
  // visible zones, drawn into the surface targets; false when the scene has none.
  Result<bool> drawSurfaces(const Scene& scene, const glm::mat4& viewProjection, const glm::vec3& eye,
                            const glm::vec3& forward);

  RendererOptions mOptions;
  std::shared_ptr<const grid::Zone> mZone;
  std::shared_ptr<const warp::Warp> mWarp;
  std::optional<ZoneOrigin> mOrigin;  // the one zone's, when setVolumes gave it
  std::vector<float> mScalars;        // the current step, kept for precision changes and resampling
  bool mScalarsHaveNaN = false;       // mScalars holds NaN (quantised, code 0 marks it)
  std::optional<std::uint64_t> mStep;
  bool mUploaded = false;  // the scalar texture holds a ScalarUpload (mScalars is empty)
  UploadCounters mCounters;
  std::unique_ptr<Gpu> mGpu;
  std::shared_ptr<ProgramCache> mPrograms;
  std::optional<ResampledLattice> mLattice;
  std::unique_ptr<MultiZone> mMulti;  // set by setVolumes with more than one zone
};

}  // namespace warpvis::render
