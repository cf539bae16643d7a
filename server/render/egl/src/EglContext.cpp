#include <warpvis/core/Environment.h>
#include <warpvis/core/Log.h>
#include <warpvis/egl/EglContext.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <charconv>
#include <sstream>

namespace warpvis::egl {
namespace {

// What to install, quoted in every "no usable device" error so the user can act on it.
constexpr const char* kMesaPackages = "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri";
constexpr const char* kNvidiaHint =
    "for an NVIDIA GPU, the NVIDIA driver's EGL library (Debian: libegl-nvidia0 from non-free)";

struct EglEntryPoints {
  PFNEGLQUERYDEVICESEXTPROC queryDevices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC queryDeviceString = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay = nullptr;
};

bool hasExtension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view all(list);
  size_t pos = 0;
  while ((pos = all.find(name, pos)) != std::string_view::npos) {
    const bool startOk = pos == 0 || all[pos - 1] == ' ';
    const size_t end = pos + name.size();
    const bool endOk = end == all.size() || all[end] == ' ';
    if (startOk && endOk) return true;
    pos = end;
  }
  return false;
}

const char* clientExtensions() {
  return eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
}

Result<EglEntryPoints> loadEntryPoints() {
  const char* ext = clientExtensions();
  EglEntryPoints ep;
  ep.queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  ep.queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  ep.getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!hasExtension(ext, "EGL_EXT_device_enumeration") || ep.queryDevices == nullptr ||
      ep.queryDeviceString == nullptr || ep.getPlatformDisplay == nullptr) {
    return makeError(ErrorCode::Unavailable,
                     std::string("libEGL offers no EGL_EXT_device_enumeration (client extensions: '") +
                         (ext ? ext : "none") + "'): no EGL vendor driver is installed; " + kMesaPackages +
                         " for Mesa llvmpipe, or " + kNvidiaHint);
  }
  return ep;
}

std::string errorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: {
      std::ostringstream s;
      s << "EGL error 0x" << std::hex << e;
      return s.str();
    }
  }
}

void APIENTRY debugCallback(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                            const GLchar* message, const void* /*user*/) {
  log::Level level = log::Level::Debug;
  switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: level = log::Level::Error; break;
    case GL_DEBUG_SEVERITY_MEDIUM: level = log::Level::Warn; break;
    case GL_DEBUG_SEVERITY_LOW: level = log::Level::Info; break;
    default: level = log::Level::Debug; break;
  }
  if (type == GL_DEBUG_TYPE_ERROR && level < log::Level::Warn) level = log::Level::Warn;
  if (!log::enabled(level)) return;
  const char* typeName = type == GL_DEBUG_TYPE_ERROR                 ? "error"
                         : type == GL_DEBUG_TYPE_PERFORMANCE         ? "performance"
                         : type == GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR ? "deprecated"
                         : type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR  ? "undefined"
                         : type == GL_DEBUG_TYPE_PORTABILITY         ? "portability"
                                                                     : "other";
  const char* sourceName = source == GL_DEBUG_SOURCE_API               ? "api"
                           : source == GL_DEBUG_SOURCE_SHADER_COMPILER ? "shader compiler"
                           : source == GL_DEBUG_SOURCE_APPLICATION     ? "application"
                                                                       : "other";
  std::ostringstream s;
  s << "GL " << sourceName << " " << typeName << " #" << id << ": "
    << (length >= 0 ? std::string_view(message, static_cast<size_t>(length)) : std::string_view(message));
  log::write(level, s.str());
}

std::string glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

bool looksSoftware(const std::string& renderer) {
  return renderer.find("llvmpipe") != std::string::npos || renderer.find("softpipe") != std::string::npos ||
         renderer.find("SWR") != std::string::npos;
}

}  // namespace

struct Context::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ContextInfo info;
};

// ---------------------------------------------------------------------------------------------
// DeviceSelection

Result<DeviceSelection> DeviceSelection::parse(std::string_view text) {
  DeviceSelection s;
  if (text.empty() || text == "auto") return s;
  if (text == "hardware" || text == "gpu") {
    s.mode = Mode::Hardware;
    return s;
  }
  if (text == "software" || text == "llvmpipe") {
    s.mode = Mode::Software;
    return s;
  }
  int index = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), index);
  if (ec == std::errc() && end == text.data() + text.size() && index >= 0) {
    s.mode = Mode::Index;
    s.index = index;
    return s;
  }
  return makeError(ErrorCode::InvalidArgument,
                   "EGL device '" + std::string(text) +
                       "' is not one of auto, hardware, software or a device index (see `warpvis info`)");
}

std::string DeviceSelection::toString() const {
  switch (mode) {
    case Mode::Auto: return "auto";
    case Mode::Hardware: return "hardware";
    case Mode::Software: return "software";
    case Mode::Index: return std::to_string(index);
  }
  return "auto";
}

Result<ContextOptions> optionsForDeviceFlag(const std::string& flag) {
  if (flag == "auto") return applyEnvironment({});
  auto sel = DeviceSelection::parse(flag);
  if (!sel) return sel.error();
  ContextOptions options;
  options.device = *sel;
  return options;
}

Result<ContextOptions> applyEnvironment(ContextOptions base) {
  if (auto v = env::get("WARPVIS_EGL_DEVICE")) {
    auto sel = DeviceSelection::parse(*v);
    if (!sel) return makeError(sel.error().code, "WARPVIS_EGL_DEVICE: " + sel.error().message);
    base.device = *sel;
  }
  if (auto v = env::get("WARPVIS_GL_DEBUG")) base.debug = (*v != "0" && *v != "off" && *v != "false");
  return base;
}

std::string ContextInfo::summary() const {
  std::ostringstream s;
  s << glRenderer << " | " << glVersion << " | vendor " << glVendor << " | EGL " << eglVersion << " (" << eglVendor
    << ") | device #" << device.index << " " << device.name << " (" << (isSoftware() ? "software" : "hardware")
    << ", platform " << platform << ")";
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// Devices

Result<std::vector<DeviceInfo>> enumerateDevices() {
  auto ep = loadEntryPoints();
  if (!ep) return ep.error();
  EGLint count = 0;
  if (!ep->queryDevices(0, nullptr, &count) || count <= 0) {
    return makeError(ErrorCode::Unavailable,
                     std::string("no EGL device found (eglQueryDevicesEXT listed none): install Mesa's EGL "
                                 "driver for llvmpipe (") +
                         kMesaPackages + "), or " + kNvidiaHint);
  }
  std::vector<EGLDeviceEXT> handles(static_cast<size_t>(count));
  ep->queryDevices(count, handles.data(), &count);
  std::vector<DeviceInfo> devices;
  for (EGLint i = 0; i < count; ++i) {
    DeviceInfo d;
    d.index = i;
    const char* ext = ep->queryDeviceString(handles[static_cast<size_t>(i)], EGL_EXTENSIONS);
    d.extensions = ext ? ext : "";
    d.kind = hasExtension(ext, "EGL_MESA_device_software") ? DeviceKind::Software : DeviceKind::Hardware;
    if (d.kind == DeviceKind::Software) {
      d.name = "software";
    } else if (hasExtension(ext, "EGL_EXT_device_drm")) {
      const char* file = ep->queryDeviceString(handles[static_cast<size_t>(i)], EGL_DRM_DEVICE_FILE_EXT);
      d.name = file ? file : "drm";
    } else if (hasExtension(ext, "EGL_NV_device_cuda")) {
      d.name = "cuda";
    } else {
      d.name = "unnamed";
    }
    devices.push_back(std::move(d));
  }
  return devices;
}

// ---------------------------------------------------------------------------------------------
// Context

namespace {

// Initialises a display and makes a GL context current on it; fills `state` on success.
Result<void> createOn(EGLDisplay display, const ContextOptions& options, Context::State& state) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    return makeError(ErrorCode::Unavailable, "eglInitialize failed: " + errorName(eglGetError()));
  }
  auto fail = [&](std::string what) -> Result<void> {
    if (state.context != EGL_NO_CONTEXT) eglDestroyContext(display, state.context);
    state.context = EGL_NO_CONTEXT;
    return makeError(ErrorCode::Unavailable, std::move(what));
  };
  const char* ext = eglQueryString(display, EGL_EXTENSIONS);
  if (!hasExtension(ext, "EGL_KHR_surfaceless_context")) {
    return fail("the EGL display lacks EGL_KHR_surfaceless_context, needed to render without a window");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(EGL_OPENGL_API) failed: " + errorName(eglGetError()));

  EGLConfig config = nullptr;  // EGL_NO_CONFIG_KHR
  if (!hasExtension(ext, "EGL_KHR_no_config_context")) {
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    EGLint n = 0;
    if (!eglChooseConfig(display, configAttribs, &config, 1, &n) || n < 1) {
      return fail("no EGL config supports desktop OpenGL: " + errorName(eglGetError()));
    }
  }
  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   options.majorVersion,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   options.minorVersion,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_CONTEXT_OPENGL_DEBUG,
                                   options.debug ? EGL_TRUE : EGL_FALSE,
                                   EGL_NONE};
  state.context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
  if (state.context == EGL_NO_CONTEXT) {
    return fail("eglCreateContext for OpenGL " + std::to_string(options.majorVersion) + "." +
                std::to_string(options.minorVersion) + " core failed: " + errorName(eglGetError()));
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, state.context)) {
    return fail("eglMakeCurrent failed: " + errorName(eglGetError()));
  }
  GLint glMajor = 0, glMinor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &glMajor);
  glGetIntegerv(GL_MINOR_VERSION, &glMinor);
  if (glMajor * 10 + glMinor < options.majorVersion * 10 + options.minorVersion) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    return fail("the context reports OpenGL " + std::to_string(glMajor) + "." + std::to_string(glMinor) +
                ", older than the " + std::to_string(options.majorVersion) + "." +
                std::to_string(options.minorVersion) + " required");
  }
  state.display = display;
  ContextInfo& info = state.info;
  info.eglVendor = eglQueryString(display, EGL_VENDOR) ? eglQueryString(display, EGL_VENDOR) : "";
  info.eglVersion = eglQueryString(display, EGL_VERSION) ? eglQueryString(display, EGL_VERSION) : "";
  info.glVendor = glString(GL_VENDOR);
  info.glRenderer = glString(GL_RENDERER);
  info.glVersion = glString(GL_VERSION);
  info.glslVersion = glString(GL_SHADING_LANGUAGE_VERSION);
  if (options.debug) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);  // messages arrive on the GL call that caused them
    glDebugMessageCallback(debugCallback, nullptr);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
    info.debugOutput = true;
  }
  return {};
}

// The devices to try, best first, for a selection.
std::vector<DeviceInfo> candidates(const std::vector<DeviceInfo>& devices, const DeviceSelection& sel) {
  std::vector<DeviceInfo> out;
  for (const DeviceInfo& d : devices) {
    const bool keep = sel.mode == DeviceSelection::Mode::Auto ||
                      (sel.mode == DeviceSelection::Mode::Hardware && d.kind == DeviceKind::Hardware) ||
                      (sel.mode == DeviceSelection::Mode::Software && d.kind == DeviceKind::Software) ||
                      (sel.mode == DeviceSelection::Mode::Index && d.index == sel.index);
    if (keep) out.push_back(d);
  }
  // Hardware first; among equals keep EGL's order (stable).
  std::stable_sort(out.begin(), out.end(), [](const DeviceInfo& a, const DeviceInfo& b) {
    return a.kind == DeviceKind::Hardware && b.kind == DeviceKind::Software;
  });
  return out;
}

}  // namespace

Result<Context> Context::create(const ContextOptions& options) {
  auto ep = loadEntryPoints();
  if (!ep) return ep.error();
  auto devices = enumerateDevices();
  if (!devices) return devices.error();

  const std::vector<DeviceInfo> tryList = candidates(*devices, options.device);
  if (tryList.empty()) {
    std::string msg = "no EGL device matches '" + options.device.toString() + "' among " +
                      std::to_string(devices->size()) + " device(s)";
    if (options.device.mode == DeviceSelection::Mode::Hardware) msg += std::string("; ") + kNvidiaHint;
    if (options.device.mode == DeviceSelection::Mode::Software) msg += std::string("; for llvmpipe: ") + kMesaPackages;
    return makeError(ErrorCode::NotFound, msg);
  }

  EGLint count = 0;
  ep->queryDevices(0, nullptr, &count);
  std::vector<EGLDeviceEXT> handles(static_cast<size_t>(count));
  ep->queryDevices(count, handles.data(), &count);

  std::string failures;
  for (const DeviceInfo& d : tryList) {
    if (d.index >= count) continue;
    EGLDisplay display =
        ep->getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, handles[static_cast<size_t>(d.index)], nullptr);
    auto state = std::make_unique<State>();
    Result<void> made = display == EGL_NO_DISPLAY
                            ? Result<void>(makeError(ErrorCode::Unavailable,
                                                     "eglGetPlatformDisplayEXT failed: " + errorName(eglGetError())))
                            : createOn(display, options, *state);
    if (made) {
      state->info.device = d;
      state->info.platform = "device";
      // A DRM device without a GPU driver can fall back to a software rasteriser: report what runs.
      if (looksSoftware(state->info.glRenderer)) state->info.device.kind = DeviceKind::Software;
      log::info("EGL context: " + state->info.summary());
      return Context(std::move(state));
    }
    failures += "\n  device #" + std::to_string(d.index) + " (" + d.name + "): " + made.error().message;
    log::debug("EGL device #" + std::to_string(d.index) + " unusable: " + made.error().message);
  }
  return makeError(ErrorCode::Unavailable, "no EGL device could create an OpenGL " +
                                               std::to_string(options.majorVersion) + "." +
                                               std::to_string(options.minorVersion) + " core context:" + failures +
                                               "\nfor llvmpipe the DRI driver is needed: " + kMesaPackages);
}

Context::Context(std::unique_ptr<State> state) : mState(std::move(state)) {}
Context::Context(Context&&) noexcept = default;
Context& Context::operator=(Context&& other) noexcept {
  if (this != &other) {
    Context dying(std::move(*this));
    mState = std::move(other.mState);
  }
  return *this;
}

Context::~Context() {
  if (!mState) return;
  if (eglGetCurrentContext() == mState->context) {
    eglMakeCurrent(mState->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(mState->display, mState->context);
  // The display is deliberately never eglTerminate()d. EGL displays are per-device process
  // singletons shared by every Context on that device, so terminating one would destroy its
  // siblings; and terminating unloads the vendor driver, which a later Context must reload.
}

Result<void> Context::makeCurrent() {
  if (!eglMakeCurrent(mState->display, EGL_NO_SURFACE, EGL_NO_SURFACE, mState->context)) {
    return makeError(ErrorCode::Internal, "eglMakeCurrent failed: " + errorName(eglGetError()));
  }
  return {};
}

void Context::releaseCurrent() {
  if (eglGetCurrentContext() == mState->context) {
    eglMakeCurrent(mState->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
}

const ContextInfo& Context::info() const {
  return mState->info;
}

}  // namespace warpvis::egl
