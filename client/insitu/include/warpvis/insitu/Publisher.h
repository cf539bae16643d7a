#pragma once
// In-situ attachment: a simulation publishes its grid once (again when it moves) and a field
// per step; a background thread sends them to warpvisd as live dataset "live/NAME" (PROTOCOL.md,
// "Publishing"), where browser users open and follow it.
//
// The simulation is never held beyond a bounded copy: publishStep copies the values into a
// bounded queue and returns. When the queue is full (the daemon is slow or gone) the policy
// applies: DropOldest drops the oldest queued step; Block waits up to blockTimeout for room and
// then drops the new step. Either is counted in stats() and reported through `report`. The
// thread reconnects every reconnectInterval while the daemon is gone, and sends the grid again
// on every new connection (the daemon keeps an equal grid as it is).

#include <warpvis/core/Result.h>
#include <warpvis/grid/CurvilinearGrid.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace warpvis::insitu {

enum class OverflowPolicy { DropOldest, Block };

struct PublisherOptions {
  std::string url = "ws://127.0.0.1:8080";
  std::string token;
  std::string dataset = "sim";  // shown as live/DATASET
  std::size_t queueSteps = 4;
  OverflowPolicy policy = OverflowPolicy::DropOldest;
  std::chrono::milliseconds blockTimeout{1000};
  std::chrono::milliseconds reconnectInterval{500};
  std::chrono::milliseconds answerTimeout{30000};
  std::chrono::milliseconds closeTimeout{2000};  // the destructor's wait for queued steps
  bool coordsFloat32 = true;                     // halves the grid's bytes (a 192×192×64 grid: 28 MB instead of 56)
  // A parallel simulation: this process is rank `rank` of `ranks` and publishes only its own
  // zones (its blocks of the decomposed grid) and their values; the daemon assembles the
  // dataset's grid and each step from every rank's part (PROTOCOL.md). Each rank has its own
  // Publisher and connection; MpiPublisher.h fills these from an MPI communicator.
  int rank = 0, ranks = 1;
  // Reports (connected, lost, dropping, refused); default: stderr. Called on either thread.
  std::function<void(const std::string&)> report;
};

enum class PublishStatus {
  Queued,
  QueuedDroppedOldest,  // queued; the oldest queued step was dropped for it
  DroppedTimeout,       // Block: no room within blockTimeout; this step was dropped
};

struct PublisherStats {
  std::uint64_t published = 0;       // publishStep calls
  std::uint64_t sent = 0;            // steps the daemon accepted
  std::uint64_t droppedOldest = 0;   // DropOldest drops
  std::uint64_t droppedTimeout = 0;  // Block drops
  std::uint64_t refused = 0;         // steps the daemon answered with an error
  std::uint64_t connects = 0;        // successful connections (1 + reconnects)
  std::size_t queued = 0;            // now in the queue
  bool connected = false;
  std::string lastError;
  double copySecondsTotal = 0.0;  // time spent inside publishStep (the simulation's cost)
};

// One zone's grid: dims and node coordinates (i fastest), either as separate x, y, z arrays
// (Fortran codes) or interleaved x y z.
struct ZoneGrid {
  std::string name;
  grid::Dims dims;
  std::vector<double> xyz;  // 3 per node, interleaved
};

class Publisher {
 public:
  static Result<std::unique_ptr<Publisher>> create(PublisherOptions options);
  ~Publisher();  // sends what is queued (up to closeTimeout), then stops
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // The grid (once; again when it moves: the same zones and dims).
  Result<void> publishGrid(std::vector<ZoneGrid> zones);
  Result<void> publishGrid(const std::vector<grid::Zone>& zones);
  Result<void> publishGrid(const std::string& zone, grid::Dims dims, const double* x, const double* y, const double* z);

  // One field at one time: values of every zone in order (the grid's node counts). Copies.
  Result<PublishStatus> publishStep(double time, const std::string& field, std::span<const float> values);

  // Waits until every queued step is sent (or timeout); true when the queue is empty.
  bool flush(std::chrono::milliseconds timeout);
  PublisherStats stats() const;

  struct Impl;

 private:
  explicit Publisher(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> mImpl;
};

}  // namespace warpvis::insitu
