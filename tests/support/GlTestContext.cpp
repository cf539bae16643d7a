#include "GlTestContext.h"

#include <warpvis/core/Environment.h>

#include <memory>

namespace warpvis::test {
namespace {

struct Shared {
  std::unique_ptr<egl::Context> context;
  std::string error;
};

Shared& shared() {
  static Shared s = [] {
    Shared out;
    egl::ContextOptions options;
    options.debug = true;
    auto withEnv = egl::applyEnvironment(options);
    if (!withEnv) {
      out.error = withEnv.error().message;
      return out;
    }
    auto ctx = egl::Context::create(*withEnv);
    if (ctx) {
      out.context = std::make_unique<egl::Context>(std::move(*ctx));
    } else {
      out.error = ctx.error().message;
    }
    return out;
  }();
  return s;
}

}  // namespace

egl::Context* sharedGlContext() {
  return shared().context.get();
}
const std::string& contextError() {
  return shared().error;
}
bool glRequired() {
  return env::get("WARPVIS_REQUIRE_GL").value_or("0") == "1";
}

}  // namespace warpvis::test
