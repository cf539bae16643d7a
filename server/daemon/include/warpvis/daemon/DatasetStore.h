#pragma once
// Datasets the daemon has opened, shared by every session that views them: the files' zones,
// one warp per zone (from the disk cache or built, with progress), and the scalar time steps
// (read on a background thread and prepared by the one quantiser, stream/Quantize.h, into a
// byte-budgeted cache, so the render thread never touches the disk and never converts).

#include <warpvis/catalog/Catalog.h>
#include <warpvis/daemon/FrameScheduler.h>
#include <warpvis/daemon/LiveDatasets.h>
#include <warpvis/daemon/Metrics.h>
#include <warpvis/daemon/ViewState.h>
#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/ZonePiece.h>
#include <warpvis/protocol/Protocol.h>
#include <warpvis/stream/StepSource.h>
#include <warpvis/warp/Warp.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace warpvis::daemon {

// One background thread running jobs: urgent ones first (in their own order), then the others
// in turns over their lanes (round robin, each lane in its own order). A lane's next job joins
// the turns when its previous one has finished, behind every lane that asked meanwhile, so one
// client's queue of slow jobs delays another client's job by the one running and no more
// (issue 18: three tangled publish_grids of one client held another's open for 190 s). The
// destructor runs what is queued, then joins.
class WorkQueue {
 public:
  explicit WorkQueue(std::string name);
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;
  enum class Priority { Normal, Urgent };
  using Lane = std::uint64_t;  // who the job is for: a session's slot; 0: the daemon's own work
  void post(std::function<void()> job, Priority priority = Priority::Normal, Lane lane = 0);
  std::size_t pending() const;
  // Runs what is queued, then joins; later posts are dropped. Idempotent.
  void stop();

 private:
  void run();
  std::string mName;
  mutable std::mutex mMutex;
  std::condition_variable mWake;
  std::deque<std::function<void()>> mUrgent;
  std::map<Lane, std::deque<std::function<void()>>> mLanes;  // lanes with jobs waiting
  std::deque<Lane> mTurns;  // lanes with jobs waiting, next first; the running lane joins when done
  std::optional<Lane> mRunning;
  std::size_t mPending = 0;
  bool mStopping = false;
  std::thread mThread;
};

struct ZoneWarp {
  std::shared_ptr<const warp::Warp> warp;
  double maxErrorWorld = 0.0;  // the §4 maximum in world units (0: not measured)
  protocol::WarpSummary summary;
};

// The warning for a zone whose warp error (maxErrorWorld, the §4 maximum in world units) is
// over half its mean cell (cube root of its volume per cell), with the reason: cells finer than
// the warp's voxels, degenerate or folded cells. Sets errorCells to that error in mean cells.
std::optional<std::string> warpWarning(const grid::Zone& zone, const warp::Warp& warp, double maxErrorWorld,
                                       double& errorCells);

// One grid generation of a moving grid (dataset::Dataset::gridGeneration): its rendered zones,
// cut from the generation's grid as generation 0's are (OpenedDataset::sources), with warps of
// generation 0's resolutions and method.
struct GridGeneration {
  std::uint64_t id = 0;           // unique in the store (0: generation 0, the dataset's own zones)
  std::size_t generation = 0;     // of the dataset
  std::uint64_t contentHash = 0;  // of the rendered zones' nodes and the warp request
  std::vector<std::shared_ptr<const grid::Zone>> zones;
  std::vector<ZoneWarp> warps;
  double buildSeconds = 0.0;  // reading the grid and building (or finding) its warps
  bool reused = false;        // the warps of an earlier generation with the same content
  // The first frame that shows it reports buildSeconds (FrameHeader::gridMs); later ones do not.
  mutable std::atomic<bool> costReported{false};
};

// The key that finds a generation's warps again: its zones' nodes, their warp resolutions and
// the method (warp::gridHash per zone, mixed).
std::uint64_t gridContentHash(const std::vector<std::shared_ptr<const grid::Zone>>& zones,
                              const std::vector<warp::Resolution>& resolutions, warp::Method method);

// Where a rendered zone comes from: a dataset zone, or a piece of one split at its seam.
struct ZoneSource {
  std::size_t datasetZone = 0;
  grid::NodeRange range;
  bool whole = true;
};

struct OpenedDataset {
  std::uint64_t id = 0;  // unique per open (GPU residency and step caching key on it)
  std::string name;
  std::shared_ptr<const dataset::Dataset> data;
  // The rendered zones: the dataset's zones, those that close on themselves split at their seams
  // (warp/Seams.h), with one warp each from one shared voxel budget. All of them are one volume
  // on the GPU; scene.zones picks the visible dataset zones.
  std::vector<std::shared_ptr<const grid::Zone>> zones;
  std::vector<ZoneWarp> warps;      // one per rendered zone
  std::vector<ZoneSource> sources;  // one per rendered zone
  // Per field: the rendered zones' steps, what the step cache reads (stream::readPreparedStep).
  // A file's are the dataset's field cut into the pieces above (stream::PieceStepSource over a
  // DatasetStepSource); a live dataset's are the in-memory series its publisher fills
  // (stream::MemoryStepSource).
  std::vector<std::shared_ptr<const stream::StepSource>> fieldSteps;
  ViewContext context;
  std::vector<std::string> notes;
  std::vector<std::string> warnings;  // problems of the picture itself (protocol::Opened::warnings)
  // Per dataset zone: the volume each node stands for (grid::nodeVolumes), the weights of the
  // value summaries that pick the display range and default opacity (render/DefaultScene.h).
  std::vector<std::shared_ptr<const std::vector<float>>> nodeWeights;
  // A moving grid: generation 0 (zones and warps above) as a GridGeneration, what fetch gives
  // for its steps; null for a fixed grid.
  std::shared_ptr<const GridGeneration> firstGrid;
  warp::Method warpMethod = warp::Method::Trilinear;  // of every generation's warps
  bool live = false;                                  // a snapshot of a live dataset (LiveDatasets.h)
  std::uint64_t liveVersion = 0;                      // increasing per snapshot of one live dataset
};

struct WarpRequest {
  std::int64_t voxels = 128 * 128 * 128;
  warp::Method method = warp::Method::Trilinear;
};

struct StoreOptions {
  std::filesystem::path warpCacheDir;  // empty: no disk cache
  // The disk cache's bound: least recently used warps go past it (0: unbounded).
  std::uint64_t warpCacheBytes = std::uint64_t{4} << 30;
  std::int64_t maxWarpVoxels = std::int64_t{256} * 256 * 256;
  std::int64_t defaultWarpVoxels = 128 * 128 * 128;
  std::size_t stepCacheBytes = std::size_t{1} << 30;
  std::size_t openDatasets = 8;  // kept open after their last session closes (LRU)
  std::int64_t maxFileBytes = std::int64_t{16} << 30;
  LiveOptions live;  // published (in-situ) datasets
  // Moving grids: generations kept built (the one shown, those read ahead, recent ones for
  // scrubbing back), and whether read-ahead builds the next ones ahead of playback (off: each is
  // built when its first step is due — the benchmark's in-line baseline).
  std::size_t gridGenerations = 4;
  bool gridReadAhead = true;
};

class DatasetStore final : public StepFeed {
 public:
  DatasetStore(catalog::Catalog catalog, StoreOptions options, render::SceneLimits limits, Metrics& metrics);
  ~DatasetStore() override;

  const catalog::Catalog& catalog() const { return mCatalog; }
  // Finishes the queued jobs and joins the builder and reader threads; the store stays valid
  // for the sessions that are still being destroyed. Idempotent. Opens still building are
  // cancelled first (cancelOpens), so the join is bounded by one task of a warp build.
  void stop();
  // Cancels every open queued or building, and every later one.
  void cancelOpens();
  const StoreOptions& options() const { return mOptions; }

  using ProgressFn = std::function<void(const protocol::Progress&)>;
  using OpenedFn = std::function<void(Result<std::shared_ptr<const OpenedDataset>>)>;
  // Opens on the builder thread (reused when already open with the same warp request); `done`
  // is called there. Names are checked by the catalog (inside the data root only); "live/…"
  // names are the live registry's (its newest snapshot, after any warp still being built).
  // The ticket says the open is still wanted: when the last ticket of the same (dataset, warp)
  // request is dropped — its sessions closed or opened something else — or the store stops, the
  // warp build stops within one of its tasks and `done` gets ErrorCode::Cancelled.
  using OpenTicket = std::shared_ptr<const void>;
  // `lane`: the asking session's (WorkQueue's fair turns between sessions).
  [[nodiscard]] OpenTicket open(const std::string& name, const WarpRequest& warp, ProgressFn progress, OpenedFn done,
                                WorkQueue::Lane lane = 0);

  // The scheduler's StepFeed: one step of some rendered zones (OpenedDataset::zones) of a field,
  // prepared in `format` with one range over those zones (stream::PreparedStep: zones, offsets,
  // decode, error bound). Cached: the step; else the read is queued on the reader thread (once
  // per key however many ask), `ready` called there when it is in or has failed, and a failed
  // read's error returned once (asking again retries).
  StepFetch fetch(const std::shared_ptr<const OpenedDataset>& ds, std::size_t field, std::size_t step,
                  const std::vector<std::size_t>& zones, ScalarFormat format,
                  const std::function<void()>& ready) override;
  // Queues the reads of those of `steps` neither cached nor being read, while the read-ahead
  // window (the k-th step ahead at k steps' footprint) stays within half of --step-cache-mb, so
  // read-ahead never evicts the steps it read before they are shown.
  void readAhead(const std::shared_ptr<const OpenedDataset>& ds, std::size_t field,
                 const std::vector<std::size_t>& steps, const std::vector<std::size_t>& zones,
                 ScalarFormat format) override;

  // Runs `job` on the reader thread (histograms, ranges: work that reads data).
  void onReader(std::function<void()> job) { mReader.post(std::move(job)); }

  std::size_t cachedStepBytes() const;  // the prepared steps held (their footprint)
  std::size_t cachedGrids();            // moving grids: the generations held built

  LiveRegistry& live() { return mLive; }
  const LiveRegistry& live() const { return mLive; }

 private:
  Result<std::shared_ptr<const OpenedDataset>> openNow(const std::string& name, const WarpRequest& warp,
                                                       const ProgressFn& progress, const std::atomic<bool>& cancel);
  // The warp of one rendered zone: from the disk cache when there is one, else built.
  Result<ZoneWarp> zoneWarp(const grid::Zone& zone, const warp::BuildParams& params,
                            const std::function<void(double)>& progress);
  // The step's scalars (fetch without the grid).
  StepFetch fetchScalars(const std::shared_ptr<const OpenedDataset>& ds, std::size_t field, std::size_t step,
                         const std::vector<std::size_t>& zones, ScalarFormat format,
                         const std::function<void()>& ready);

  catalog::Catalog mCatalog;
  StoreOptions mOptions;
  render::SceneLimits mLimits;
  Metrics& mMetrics;
  // Who still wants each (dataset, warp) request; shared with the tickets, which may outlive
  // the store (a session destroyed after it).
  struct Demands;
  std::shared_ptr<Demands> mDemands;

  std::mutex mOpenMutex;                                                          // the builder thread's own map
  std::list<std::pair<std::string, std::shared_ptr<const OpenedDataset>>> mOpen;  // most recent first
  std::uint64_t mNextId = 1;

  // dataset, field, step, format, rendered zones
  using StepKey = std::tuple<std::uint64_t, std::size_t, std::size_t, ScalarFormat, std::vector<std::size_t>>;
  mutable std::mutex mStepMutex;
  struct CachedStep {
    std::shared_ptr<const stream::PreparedStep> step;
    std::list<StepKey>::iterator lru;
  };
  std::map<StepKey, CachedStep> mSteps;
  std::list<StepKey> mStepLru;  // most recent first
  std::map<StepKey, std::vector<std::function<void()>>> mInFlight;
  std::map<StepKey, Error> mStepErrors;
  std::size_t mStepBytes = 0;
  // Queues the read of `key` unless it is in flight already (lock held); `ready` is called when
  // done. Reads somebody waits for go before read-ahead (a scrub does not wait behind the steps
  // playback would have shown next).
  void queueRead(const std::shared_ptr<const OpenedDataset>& ds, const StepKey& key, std::function<void()> ready,
                 WorkQueue::Priority priority);

  // Moving grids' generations, built on the builder thread (GridGenerations.cpp): a few kept by
  // (dataset, generation), least recently used evicted; found again by content (a grid that
  // comes back, another dataset of the same grid) while some frame or cache entry holds them.
  using GridKey = std::pair<std::uint64_t, std::size_t>;  // dataset id, generation
  struct GridFetch {
    std::shared_ptr<const GridGeneration> grid;
    std::optional<Error> error;
  };
  GridFetch fetchGrid(const std::shared_ptr<const OpenedDataset>& ds, std::size_t generation,
                      std::function<void()> ready, WorkQueue::Priority priority);
  Result<std::shared_ptr<const GridGeneration>> buildGrid(const OpenedDataset& ds, std::size_t generation);
  std::mutex mGridMutex;
  std::list<std::pair<GridKey, std::shared_ptr<const GridGeneration>>> mGrids;  // most recent first
  std::map<GridKey, std::vector<std::function<void()>>> mGridsInFlight;
  std::map<GridKey, Error> mGridErrors;
  std::map<std::uint64_t, std::weak_ptr<const GridGeneration>> mGridsByContent;
  std::uint64_t mNextGridId = 1;
  std::atomic<bool> mGridCancel{false};  // stop(): builds end within a task

  LiveRegistry mLive;  // builds on mBuilder: declared before it, so it outlives the thread

  // Last: destroyed (joined) first, while the state above is still alive.
  WorkQueue mBuilder{"builder"};
  WorkQueue mReader{"reader"};
};

}  // namespace warpvis::daemon
