// parseRequest, on any text a client can send. Besides not crashing: a request that parses
// serialises (the client library's toJson) to a text that parses to the same request.
#include <warpvis/protocol/Protocol.h>

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace warpvis::protocol;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = parseRequest(text, 1 << 20);
  if (const auto* request = std::get_if<Request>(&parsed)) {
    const nlohmann::json once = toJson(*request);
    auto again = parseRequest(once.dump(), 1 << 20);
    const auto* back = std::get_if<Request>(&again);
    if (!back || toJson(*back) != once) std::abort();  // what the client writes, the daemon reads the same
  }
  return 0;
}
