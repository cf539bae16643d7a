warpvis_add_library(warpvis_service
  SOURCES src/HttpServer.cpp src/WsConnection.cpp
  PUBLIC_DEPS warpvis::warpvis_core
  PRIVATE_DEPS Boost::headers)
