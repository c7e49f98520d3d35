// Opening libmujoco at run time: treevo/envs/mujoco.hpp's load_mujoco and
// mujoco_loaded.
#include "mujoco_library.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include "treevo/envs/mujoco.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <dlfcn.h>
#define TREEVO_HAS_DLOPEN 1
#endif

namespace treevo {

namespace mujoco_detail {
namespace {

// mjVERSION_HEADER of the headers in cpp/third_party/mujoco (MuJoCo 4.2.0).
constexpr int kVersion = 4002000;

// 4002000 -> "4.2.0"
std::string version_string(int v) {
  return std::to_string(v / 1000000) + "." + std::to_string(v / 1000 % 1000) + "." + std::to_string(v % 1000);
}

std::mutex load_mutex;
std::atomic<const Api*> loaded{nullptr};
std::string loaded_path;  // guarded by load_mutex
std::string last_error = "libmujoco is not loaded";

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working
// directory; a training run would leave one wherever it ran. Instead each
// distinct warning goes to stderr once (the model compiler's deprecation
// notices come with every model loaded).
void warn_once(const char* message) {
  static std::mutex mutex;
  static std::set<std::string> seen;
  const std::lock_guard lock(mutex);
  if (seen.insert(message).second) std::fprintf(stderr, "MuJoCo warning: %s\n", message);
}

#ifdef TREEVO_HAS_DLOPEN
template <class F>
void resolve(void* library, const char* name, F& function, const std::string& path) {
  function = reinterpret_cast<F>(dlsym(library, name));
  if (function == nullptr) throw std::runtime_error(path + " has no function " + name + ": is it libmujoco?");
}

const Api* open(const std::string& path) {
  // Never closed: envs made from it may live until the process ends.
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) throw std::runtime_error("cannot open libmujoco at " + path + ": " + dlerror());
  auto a = std::make_unique<Api>();
  resolve(library, "mj_version", a->mj_version, path);
  if (a->mj_version() != kVersion)
    throw std::runtime_error(path + " is MuJoCo " + version_string(a->mj_version()) + ", treevo is built for " +
                             version_string(kVersion) + " (pip install mujoco==" + version_string(kVersion) + ")");
  resolve(library, "mj_defaultVFS", a->mj_defaultVFS, path);
  resolve(library, "mj_addBufferVFS", a->mj_addBufferVFS, path);
  resolve(library, "mj_deleteVFS", a->mj_deleteVFS, path);
  resolve(library, "mj_loadXML", a->mj_loadXML, path);
  resolve(library, "mj_deleteModel", a->mj_deleteModel, path);
  resolve(library, "mj_makeData", a->mj_makeData, path);
  resolve(library, "mj_copyData", a->mj_copyData, path);
  resolve(library, "mj_resetData", a->mj_resetData, path);
  resolve(library, "mj_deleteData", a->mj_deleteData, path);
  resolve(library, "mj_forward", a->mj_forward, path);
  resolve(library, "mj_step", a->mj_step, path);
  resolve(library, "mj_rnePostConstraint", a->mj_rnePostConstraint, path);
  resolve(library, "mju_user_warning", a->mju_user_warning, path);
  // Another handler (the mujoco Python package's) stays in charge.
  if (*a->mju_user_warning == nullptr) *a->mju_user_warning = &warn_once;
  return a.release();  // lives as long as the library
}
#else
const Api* open(const std::string& path) {
  throw std::runtime_error("cannot open libmujoco at " + path + ": treevo opens it only on Linux and macOS");
}
#endif

}  // namespace

const Api* api() {
  if (const Api* a = loaded.load(std::memory_order_acquire)) return a;
  static std::once_flag from_environment;
  std::call_once(from_environment, [] {
    if (const char* path = std::getenv("TREEVO_MUJOCO_LIB"); path != nullptr && *path != '\0') {
      try {
        load_mujoco(path);
      } catch (const std::runtime_error& e) {
        const std::lock_guard lock(load_mutex);
        last_error = std::string("TREEVO_MUJOCO_LIB: ") + e.what();
      }
    }
  });
  return loaded.load(std::memory_order_acquire);
}

std::string load_error() {
  const std::lock_guard lock(load_mutex);
  return last_error;
}

}  // namespace mujoco_detail

std::string mujoco_required_version() { return mujoco_detail::version_string(mujoco_detail::kVersion); }

void load_mujoco(const std::string& path) {
  using namespace mujoco_detail;
  const std::lock_guard lock(load_mutex);
  if (loaded.load() != nullptr) {
    if (path == loaded_path) return;
    throw std::runtime_error("libmujoco is already loaded from " + loaded_path + ", not loading " + path);
  }
  try {
    loaded.store(open(path), std::memory_order_release);
    loaded_path = path;
  } catch (const std::runtime_error& e) {
    last_error = e.what();
    throw;
  }
}

bool mujoco_loaded() { return mujoco_detail::api() != nullptr; }

}  // namespace treevo
