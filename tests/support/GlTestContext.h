#pragma once
// The one EGL context a GL test executable shares, created on first use with GL debug output
// on. Without a usable context, GL tests skip, or fail when WARPVIS_REQUIRE_GL=1 (CI).

#include <warpvis/egl/EglContext.h>

#include <gtest/gtest.h>

namespace warpvis::test {

// The shared context, or nullptr when none could be created (the reason is in contextError()).
egl::Context* sharedGlContext();
const std::string& contextError();
bool glRequired();

}  // namespace warpvis::test

// Put at the top of every GL test body.
#define WARPVIS_REQUIRE_GL_CONTEXT()                                                                     \
  do {                                                                                                   \
    if (::warpvis::test::sharedGlContext() == nullptr) {                                                 \
      if (::warpvis::test::glRequired()) FAIL() << "no GL context: " << ::warpvis::test::contextError(); \
      GTEST_SKIP() << "no GL context: " << ::warpvis::test::contextError();                              \
    }                                                                                                    \
  } while (0)
