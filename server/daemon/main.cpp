// warpvisd: the rendering daemon. Today it opens the EGL context (proving the renderer with the
// exact self-test), loads a dataset (the generated demo by default) and serves the browser
// client and its status over HTTP on loopback. Later issues add the WebSocket frame protocol.

#include <warpvis/core/Log.h>
#include <warpvis/core/Version.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/grid/DemoDataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/selftest/TestPattern.h>
#include <warpvis/service/HttpServer.h>
#include <warpvis/web/WebFiles.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>

namespace {

using namespace warpvis;
using nlohmann::json;

bool isLoopback(const std::string& address) {
  return address == "127.0.0.1" || address == "::1" || address.rfind("127.", 0) == 0;
}

json datasetSummary(const grid::RawDataset& ds, const std::vector<grid::Zone>& zones) {
  json zs = json::array();
  for (const grid::Zone& z : zones) {
    const auto& b = z.bounds();
    zs.push_back({{"name", z.name()},
                  {"dims", {z.dims().ni, z.dims().nj, z.dims().nk}},
                  {"lo", {b.lo.x, b.lo.y, b.lo.z}},
                  {"hi", {b.hi.x, b.hi.y, b.hi.z}}});
  }
  json fs = json::array();
  for (const grid::RawFieldDesc& f : ds.desc().fields) {
    fs.push_back({{"name", f.name},
                  {"steps", f.steps.size()},
                  {"firstTime", f.steps.empty() ? 0.0 : f.steps.front().time},
                  {"lastTime", f.steps.empty() ? 0.0 : f.steps.back().time}});
  }
  return {{"name", ds.desc().name}, {"zones", zs}, {"fields", fs}};
}

int run(int argc, char** argv) {
  CLI::App app{"warpvisd: remote volume rendering of time-varying curvilinear grids"};
  std::string demoDir = "warpvis-demo";
  std::string datasetPath;
  service::ServerOptions server;
  std::string eglDevice = "auto";
  std::string logLevel;
  bool glDebug = false;
  app.add_option("--demo", demoDir, "Folder for the generated demo dataset (written on first start)");
  app.add_option("--dataset", datasetPath, "A warpvis-raw dataset descriptor (.json) to serve instead of the demo");
  app.add_option("--bind", server.bindAddress, "Address to listen on (loopback only until token auth lands)");
  app.add_option("--port", server.port, "TCP port (0 picks a free one)");
  app.add_option("--egl-device", eglDevice, "EGL device: auto, hardware, software or an index");
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error or off");
  app.add_flag("--gl-debug", glDebug, "Create a debug GL context and log GL debug messages");
  app.set_version_flag("--version", std::string("warpvisd ") + kVersion);
  CLI11_PARSE(app, argc, argv);

  if (!logLevel.empty()) {
    log::Level l;
    if (!log::parseLevel(logLevel, l)) {
      std::cerr << "warpvisd: --log-level '" << logLevel << "' is not trace, debug, info, warn, error or off\n";
      return 2;
    }
    log::setLevel(l);
  }
  if (!isLoopback(server.bindAddress)) {
    std::cerr << "warpvisd: refusing to bind " << server.bindAddress
              << ": serving beyond loopback requires token authentication, which this version does not have yet\n";
    return 2;
  }

  // Renderer first: a machine that cannot render should say so before anything else.
  auto selection = egl::DeviceSelection::parse(eglDevice);
  if (!selection) {
    std::cerr << "warpvisd: " << selection.error().message << '\n';
    return 2;
  }
  egl::ContextOptions ctxOptions;
  ctxOptions.device = *selection;
  ctxOptions.debug = glDebug;
  if (eglDevice == "auto") {
    auto withEnv = egl::applyEnvironment(ctxOptions);
    if (!withEnv) {
      std::cerr << "warpvisd: " << withEnv.error().message << '\n';
      return 2;
    }
    ctxOptions = *withEnv;
  }
  auto context = egl::Context::create(ctxOptions);
  if (!context) {
    std::cerr << "warpvisd: " << context.error().message << '\n';
    return 1;
  }
  auto pattern = selftest::renderTestPattern(256, 256);
  if (!pattern || pattern->mismatches != 0) {
    std::cerr << "warpvisd: the GL self-test failed: "
              << (pattern ? std::to_string(pattern->mismatches) + " of 65536 pixels differ" : pattern.error().message)
              << '\n';
    return 1;
  }

  std::filesystem::path descriptor = datasetPath;
  if (descriptor.empty()) {
    auto demo = grid::ensureDemoDataset(demoDir);
    if (!demo) {
      std::cerr << "warpvisd: cannot create the demo dataset: " << demo.error().message << '\n';
      return 1;
    }
    descriptor = *demo;
  }
  auto dataset = grid::RawDataset::open(descriptor);
  if (!dataset) {
    std::cerr << "warpvisd: " << dataset.error().message << '\n';
    return 1;
  }
  std::vector<grid::Zone> zones;
  for (size_t z = 0; z < dataset->desc().zones.size(); ++z) {
    auto zone = dataset->readZone(z);
    if (!zone) {
      std::cerr << "warpvisd: " << zone.error().message << '\n';
      return 1;
    }
    zones.push_back(std::move(*zone));
  }

  const egl::ContextInfo& gl = context->info();
  const std::string status = json{{"version", kVersion},
                                  {"renderer",
                                   {{"glRenderer", gl.glRenderer},
                                    {"glVersion", gl.glVersion},
                                    {"glVendor", gl.glVendor},
                                    {"deviceIndex", gl.device.index},
                                    {"deviceName", gl.device.name},
                                    {"software", gl.isSoftware()},
                                    {"selfTest", "exact (256×256 test pattern, 0 pixels differ)"}}},
                                  {"dataset", datasetSummary(*dataset, zones)}}
                                 .dump();
  std::map<std::string, service::Handler> routes;
  routes["/healthz"] = [] { return service::HttpResponse{200, "text/plain; charset=utf-8", "ok\n"}; };
  routes["/api/status"] = [status] { return service::HttpResponse{200, "application/json", status}; };

  // Block the stop signals before any thread starts, so only sigwait below receives them.
  sigset_t stopSignals;
  sigemptyset(&stopSignals);
  sigaddset(&stopSignals, SIGINT);
  sigaddset(&stopSignals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stopSignals, nullptr);

  auto http = service::HttpServer::start(server, std::move(routes), web::embeddedFiles());
  if (!http) {
    std::cerr << "warpvisd: " << http.error().message << '\n';
    return 1;
  }
  const std::string host =
      server.bindAddress.find(':') != std::string::npos ? "[" + server.bindAddress + "]" : server.bindAddress;
  std::cout << "warpvisd " << kVersion << " serving '" << dataset->desc().name << "' on " << gl.glRenderer << "\n"
            << "open http://" << host << ":" << (*http)->port() << "/" << std::endl;

  int sig = 0;
  sigwait(&stopSignals, &sig);
  log::info(std::string("stopping on signal ") + std::to_string(sig));
  (*http)->stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "warpvisd: unexpected error: " << e.what() << '\n';
    return 1;
  }
}
