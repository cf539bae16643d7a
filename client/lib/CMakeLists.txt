# The C++ client library of the wire protocol (scripted clients, tests, benchmarks).
warpvis_add_library(warpvis_client
  SOURCES src/Connection.cpp src/Client.cpp
  PUBLIC_DEPS warpvis::warpvis_protocol warpvis::warpvis_image
  PRIVATE_DEPS warpvis::warpvis_encode Boost::headers)
