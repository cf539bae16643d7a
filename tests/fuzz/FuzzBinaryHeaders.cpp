// The two binary messages: frames (daemon → client, read by the client library) and publish
// data (client → daemon). A header that reads writes back to one that reads the same.
#include <warpvis/protocol/Protocol.h>

#include <cstdint>
#include <cstdlib>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace warpvis::protocol;
  const std::span<const std::uint8_t> message(data, size);
  if (auto frame = readFrameHeader(message)) {
    const auto payload = message.subspan(kFrameHeaderBytes);
    const auto rewritten = makeFrameMessage(*frame, payload);
    auto back = readFrameHeader(rewritten);
    if (!back || makeFrameMessage(*back, payload) != rewritten) std::abort();
  }
  if (auto publish = readPublishHeader(message)) {
    const auto head = makePublishHeader(*publish);
    auto back = readPublishHeader(message);
    if (!back || back->requestId != publish->requestId || back->payloadBytes != publish->payloadBytes ||
        makePublishHeader(*back) != head || publish->payloadBytes != size - kPublishHeaderBytes) {
      std::abort();
    }
  }
  return 0;
}
