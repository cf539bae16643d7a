# Frame encoding: JPEG through libjpeg-turbo's TurboJPEG API (2.1: tjCompress2/tjDecompress2),
# PNG through warpvis_image, and a pool of encoder threads. TurboJPEG stays private: callers see
# only Image, options and bytes. Debian's libturbojpeg0-dev ships no CMake package, so the header
# and library are found by name.
find_path(TURBOJPEG_INCLUDE_DIR turbojpeg.h REQUIRED)
find_library(TURBOJPEG_LIBRARY NAMES turbojpeg REQUIRED)

# Video streams (Video.h): FFmpeg 5.1's libavcodec (with libx264 and libvpx), libavformat for
# files, libswscale for the colour conversion, from Debian's archive through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

warpvis_add_library(warpvis_encode
  SOURCES src/Encode.cpp src/EncoderPool.cpp src/Video.cpp
  PUBLIC_DEPS warpvis::warpvis_core warpvis::warpvis_image
  PRIVATE_DEPS ${TURBOJPEG_LIBRARY} PkgConfig::LIBAV Threads::Threads)
target_include_directories(warpvis_encode PRIVATE ${TURBOJPEG_INCLUDE_DIR})
