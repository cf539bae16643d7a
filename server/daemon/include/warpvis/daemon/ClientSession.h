#pragma once
// One client's session: reads its protocol requests, keeps its view (dataset, field, scene,
// encoding) and hands render work to the FrameScheduler. Requests are answered in the order
// they arrive; a bad request gets an `error` naming what is wrong and changes nothing.

#include <warpvis/catalog/Listing.h>
#include <warpvis/daemon/DatasetStore.h>
#include <warpvis/daemon/FrameScheduler.h>
#include <warpvis/service/WebSocket.h>

#include <filesystem>
#include <mutex>
#include <span>
#include <utility>

namespace warpvis::daemon {

struct SessionContext {
  DatasetStore& store;
  const catalog::Listing& listing;  // what list_datasets answers of the catalog
  FrameScheduler& scheduler;
  Metrics& metrics;
  protocol::HelloReply hello;
  std::size_t maxMessageBytes = 64 * 1024;
  std::size_t maxPublishBytes = 0;  // 0: publishing is off
  // A session that asks for no work (open, scene, play, pause, histogram, publish) for this long
  // is closed at its next message: hello, list_datasets and stats alone do not hold a slot
  // (the network layer closes a session that sends nothing at all after the same time).
  std::chrono::seconds idle{3600};
};

// An error message as a client may read it: paths inside the data root made relative to it (the
// names a client opens), the warp cache's folder named "<warp cache>/". Every error a session
// sends goes through it.
std::string clientSafeMessage(std::string message, const std::filesystem::path& dataRoot,
                              const std::filesystem::path& warpCache);

class ClientSession : public service::WsSession,
                      public RenderClient,
                      public std::enable_shared_from_this<ClientSession> {
 public:
  static std::shared_ptr<ClientSession> create(SessionContext& context,
                                               std::weak_ptr<service::WsConnection> connection);
  ~ClientSession() override;

  void onMessage(std::string_view data, bool binary) override;
  void onClose() override;

  void frameReady(std::shared_ptr<const std::vector<std::uint8_t>> message, const FrameReport& report) override;
  void renderFailed(std::optional<std::int64_t> requestId, const protocol::ProtocolError& error) override;
  void playStateChanged(std::optional<std::int64_t> requestId, const protocol::PlayState& state) override;

 private:
  ClientSession(SessionContext& context, std::weak_ptr<service::WsConnection> connection);
  void send(const nlohmann::json& message);
  void sendError(std::optional<std::int64_t> id, protocol::ErrorCode code, std::string message);
  // The open dataset (null: none) and the session's view, as one snapshot.
  std::pair<std::shared_ptr<const OpenedDataset>, ViewState> openView();
  void handle(std::optional<std::int64_t> id, const protocol::Open& open);
  void handle(std::optional<std::int64_t> id, const protocol::SceneUpdate& update);
  void handle(std::optional<std::int64_t> id, const protocol::Play& play);
  void handle(std::optional<std::int64_t> id, const protocol::KeyframeRequest& request);
  void handle(std::optional<std::int64_t> id, const protocol::HistogramRequest& request);
  void handlePublish(std::optional<std::int64_t> id, protocol::RequestBody request);
  void onPublishData(std::span<const std::uint8_t> data);
  // A new snapshot of the live dataset this session shows (any thread).
  void liveUpdated(const std::shared_ptr<const OpenedDataset>& snapshot);
  nlohmann::json statsJson();
  void opened(std::optional<std::int64_t> id, std::shared_ptr<const OpenedDataset> dataset,
              std::optional<std::string> field);

  SessionContext& mContext;
  std::weak_ptr<service::WsConnection> mConnection;
  std::uint64_t mSlot = 0;
  bool mClosed = false;
  std::chrono::steady_clock::time_point mLastWork = std::chrono::steady_clock::now();  // network thread

  std::mutex mMutex;  // the view and the counters below (network, builder, render, encoder threads)
  std::shared_ptr<const OpenedDataset> mDataset;
  ViewState mView;
  std::uint64_t mOpenGeneration = 0;     // a later open supersedes an earlier one still building
  DatasetStore::OpenTicket mOpenTicket;  // the open this session wants (DatasetStore::open)
  std::uint64_t mFrames = 0, mFrameBytes = 0, mReused = 0, mErrors = 0;
  double mLastRenderMs = 0, mLastEncodeMs = 0, mLastQueueMs = 0;
  std::uint64_t mLiveToken = 0;           // subscription to the open live dataset (0: none)
  std::optional<std::int64_t> mFollowId;  // the scene request that asked to follow

  // A publish request waiting for its binary data (network thread only).
  struct PendingPublish {
    std::optional<std::int64_t> id;
    protocol::RequestBody request;
    std::uint64_t bytes = 0;
    bool refused = false;  // already answered with an error: swallow its data
  };
  std::optional<PendingPublish> mPending;
};

}  // namespace warpvis::daemon
