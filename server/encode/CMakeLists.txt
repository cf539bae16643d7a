# Frame encoding: JPEG through libjpeg-turbo's TurboJPEG API (2.1: tjCompress2/tjDecompress2),
# PNG through warpvis_image, and a pool of encoder threads. TurboJPEG stays private: callers see
# only Image, options and bytes. Debian's libturbojpeg0-dev ships no CMake package, so the header
# and library are found by name.
find_path(TURBOJPEG_INCLUDE_DIR turbojpeg.h REQUIRED)
find_library(TURBOJPEG_LIBRARY NAMES turbojpeg REQUIRED)

warpvis_add_library(warpvis_encode
  SOURCES src/Encode.cpp src/EncoderPool.cpp
  PUBLIC_DEPS warpvis::warpvis_core warpvis::warpvis_image
  PRIVATE_DEPS ${TURBOJPEG_LIBRARY} Threads::Threads)
target_include_directories(warpvis_encode PRIVATE ${TURBOJPEG_INCLUDE_DIR})
