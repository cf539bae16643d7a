warpvis_add_library(warpvis_service
  SOURCES src/HttpServer.cpp
  PUBLIC_DEPS warpvis::warpvis_core
  PRIVATE_DEPS Boost::headers)
