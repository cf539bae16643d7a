#pragma once
// Headless OpenGL 4.5 core contexts through EGL devices (EGL_EXT_device_enumeration), with no
// window system or display server. Hardware devices (NVIDIA, a DRM GPU) are preferred over
// Mesa's software device (llvmpipe); the choice can be forced by option or by
// WARPVIS_EGL_DEVICE=auto|hardware|software|<index>.

#include <warpvis/core/Result.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace warpvis::egl {

enum class DeviceKind { Hardware, Software };

struct DeviceInfo {
  int index = -1;  // position in eglQueryDevicesEXT's list
  DeviceKind kind = DeviceKind::Hardware;
  std::string name;        // DRM node, "cuda", "software" or "unnamed"
  std::string extensions;  // the device's EGL extension string
};

// Which device to use: a preference or one exact index.
struct DeviceSelection {
  enum class Mode { Auto, Hardware, Software, Index } mode = Mode::Auto;
  int index = -1;  // only for Mode::Index

  // Parses "auto", "hardware" (or "gpu"), "software" (or "llvmpipe"), or a device index.
  static Result<DeviceSelection> parse(std::string_view text);
  std::string toString() const;
};

struct ContextOptions {
  DeviceSelection device;
  bool debug = false;  // a debug context with GL debug output routed to warpvis::log
  int majorVersion = 4;
  int minorVersion = 5;
};

// `base`, with WARPVIS_EGL_DEVICE and WARPVIS_GL_DEBUG applied when set.
Result<ContextOptions> applyEnvironment(ContextOptions base);

// The options a command-line `--egl-device` value asks for: "auto" leaves the choice to the
// environment (applyEnvironment), anything else is parsed as a DeviceSelection and wins over it.
Result<ContextOptions> optionsForDeviceFlag(const std::string& flag);

struct ContextInfo {
  DeviceInfo device;
  std::string platform;  // "device" or "surfaceless"
  std::string eglVendor;
  std::string eglVersion;
  std::string glVendor;
  std::string glRenderer;
  std::string glVersion;
  std::string glslVersion;
  bool debugOutput = false;  // GL debug messages reach the logger

  bool isSoftware() const { return device.kind == DeviceKind::Software; }
  std::string summary() const;  // one line for logs and `warpvis info`
};

// The EGL devices the system offers, in the order EGL lists them. Fails (naming the package to
// install) when libEGL cannot enumerate devices or none exists.
Result<std::vector<DeviceInfo>> enumerateDevices();

// One EGL display + OpenGL context, current on the thread that created it until destroyed.
// Move-only. Call every GL function on the thread that owns the context.
class Context {
 public:
  static Result<Context> create(const ContextOptions& options = {});

  Context(Context&&) noexcept;
  Context& operator=(Context&&) noexcept;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  // Makes the context current on the calling thread (for hand-over to a render thread).
  Result<void> makeCurrent();
  // Detaches the context from the calling thread.
  void releaseCurrent();

  const ContextInfo& info() const;

  struct State;

 private:
  explicit Context(std::unique_ptr<State> state);
  std::unique_ptr<State> mState;
};

}  // namespace warpvis::egl
