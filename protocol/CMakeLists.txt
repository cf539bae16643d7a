# The wire protocol: message shapes, error codes and the binary frame header (PROTOCOL.md).
warpvis_add_library(warpvis_protocol
  SOURCES src/Requests.cpp src/Messages.cpp
  PUBLIC_DEPS warpvis::warpvis_core nlohmann_json::nlohmann_json)
