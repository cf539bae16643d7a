#pragma once
// Live datasets: what simulations publish in situ (publish_grid, publish_step), served under
// "live/NAME" next to the catalog's datasets. Each live dataset keeps its grid, the warp built
// for it (on the store's builder thread; a moved grid gets a new warp and the switch happens
// when it is ready) and a bounded ring of its newest steps.
//
// What sessions see is a snapshot: an immutable OpenedDataset made anew whenever a step (or a
// new warp) arrives. Snapshots of one grid generation share its id, zones and warps, so the GPU
// volume and the step cache carry over from one snapshot to the next; step indices count every
// step ever published (a step that left the ring reads as `unavailable`). Sessions that opened
// a live dataset subscribe to its snapshots (ClientSession follows the newest step with them).

#include <warpvis/daemon/Metrics.h>
#include <warpvis/daemon/ViewState.h>
#include <warpvis/protocol/Protocol.h>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace warpvis::daemon {

struct OpenedDataset;

struct LiveOptions {
  std::size_t ringSteps = 16;                 // newest steps kept per live dataset
  std::int64_t warpVoxels = 128 * 128 * 128;  // warp budget per zone
  std::size_t maxDatasets = 16;               // live datasets at most
  std::size_t maxFields = 16;                 // fields per live dataset at most (each keeps its ring)
};

class LiveRegistry {
 public:
  // Runs a job on the builder thread, in the lane of the session that asked (WorkQueue::Lane).
  using Post = std::function<void(std::function<void()>, std::uint64_t lane)>;
  LiveRegistry(LiveOptions options, render::SceneLimits limits, Metrics& metrics, Post post);
  ~LiveRegistry();
  LiveRegistry(const LiveRegistry&) = delete;
  LiveRegistry& operator=(const LiveRegistry&) = delete;

  static constexpr const char* kPrefix = "live/";
  static bool isLive(const std::string& name);  // "live/…"
  const LiveOptions& options() const { return mOptions; }

  // The payload is the request's binary data (its size already checked against the request).
  // The grid's warps build in the publisher's `lane`; a newer grid of the same dataset cancels
  // the build of an older one (within one of its tasks), and stop() cancels every build.
  Result<protocol::Published> publishGrid(const protocol::PublishGrid& request, std::span<const std::uint8_t> payload,
                                          std::uint64_t lane = 0);
  Result<protocol::Published> publishStep(const protocol::PublishStep& request, std::span<const std::uint8_t> payload);

  // The zones of a live dataset (by its short name, as in publish requests), to size a step.
  // A parallel dataset's: those of `rank` (its step payloads hold those zones' values).
  Result<std::vector<protocol::PublishZone>> zonesOf(const std::string& shortName,
                                                     std::optional<std::int64_t> rank = std::nullopt) const;
  bool exists(const std::string& fullName) const;
  // The newest snapshot, or nullptr while there is no warp or no step yet.
  std::shared_ptr<const OpenedDataset> current(const std::string& fullName) const;
  std::vector<protocol::DatasetSummary> list() const;

  // Cancels the warp builds running or queued (the store is stopping).
  void stop();

  using Listener = std::function<void(const std::shared_ptr<const OpenedDataset>&)>;
  std::uint64_t subscribe(const std::string& fullName, Listener listener);
  void unsubscribe(std::uint64_t token);

 private:
  struct Live;
  void buildWarps(const std::shared_ptr<Live>& live, std::uint64_t generation,
                  std::vector<std::shared_ptr<const grid::Zone>> zones, const std::atomic<bool>& cancel);
  // The step a publish_step adds to (a new one, or the last one's time: another field), or why
  // it cannot (an older time, a field published twice, too many fields). Lock held.
  Result<std::size_t> stepIndex(const Live& live, const protocol::PublishStep& request) const;
  // Adds a whole step's values (every zone) of one field; returns its index. Lock held.
  Result<std::size_t> commitStep(Live& live, const protocol::PublishStep& request,
                                 std::vector<std::vector<float>> values);
  // A parallel dataset's rank of a request: given, in range, its grid sent. Lock held.
  Result<std::int64_t> checkRank(const Live& live, std::optional<std::int64_t> rank, const char* what) const;
  // Makes the snapshot from the live state (lock held) and returns the listeners to tell.
  std::vector<Listener> refresh(Live& live);
  void notify(const std::vector<Listener>& listeners, const std::shared_ptr<const OpenedDataset>& snapshot);

  LiveOptions mOptions;
  render::SceneLimits mLimits;
  Metrics& mMetrics;
  Post mPost;
  bool mStopping = false;  // after stop(): builds are cancelled as they are posted (mMutex)

  mutable std::mutex mMutex;
  std::map<std::string, std::shared_ptr<Live>> mLive;  // by full name
  std::map<std::uint64_t, std::pair<std::string, Listener>> mListeners;
  std::uint64_t mNextToken = 1, mNextId = 1;
};

}  // namespace warpvis::daemon
