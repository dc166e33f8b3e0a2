// Finds and loads libtissueq_media.so (media.hpp).
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>

#include "tissueq/hal/video/media.hpp"

#ifndef TISSUEQ_MEDIA_INSTALL_DIR
#error "TISSUEQ_MEDIA_INSTALL_DIR: the install directory of libtissueq_media.so (CMake sets it)"
#endif

namespace tissueq::hal::video {

namespace {

constexpr const char* kModuleName = "libtissueq_media.so";

struct Loaded {
  Media* media = nullptr;
  std::string error;
};

std::string executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string{} : exe.parent_path().string();
}

// dlopen + dlsym of one candidate; nullptr with `why` set when it fails.
Media* try_load(const std::string& path, std::string& why) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* e = ::dlerror();
    why = e != nullptr ? e : "dlopen failed";
    return nullptr;
  }
  using Entry = Media* (*)();
  // Kept loaded for the process's life: its objects' code lives in it.
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, kMediaEntryPoint));
  if (entry == nullptr) {
    why = std::string("no ") + kMediaEntryPoint + " in it (a module of another tissueq version?)";
    return nullptr;
  }
  Media* m = entry();
  if (m == nullptr) why = std::string(kMediaEntryPoint) + " returned no object";
  return m;
}

Loaded load() {
  Loaded out;
  std::string tried;
  auto attempt = [&](const std::string& path) {
    std::string why;
    if (Media* m = try_load(path, why)) {
      out.media = m;
      return true;
    }
    // dlerror() names the file itself; other reasons do not.
    tried += (tried.empty() ? "" : "; ") + (why.rfind(path, 0) == 0 ? why : path + ": " + why);
    return false;
  };
  if (const char* env = std::getenv("TISSUEQ_MEDIA_MODULE"); env != nullptr && *env != '\0') {
    if (!attempt(env))
      out.error = "cannot load the image/video module (TISSUEQ_MEDIA_MODULE): " + tried;
    return out;
  }
  const std::string exe = executable_dir();
  if (!exe.empty()) {
    const std::filesystem::path p =
        std::filesystem::path(exe) / ".." / "lib" / "tissueq" / kModuleName;
    if (std::filesystem::exists(p) && attempt(p.lexically_normal().string())) return out;
  }
  const std::string installed = std::string(TISSUEQ_MEDIA_INSTALL_DIR) + "/" + kModuleName;
  if (attempt(installed)) return out;
  out.error = "cannot load the image/video module " + std::string(kModuleName) +
              " (looked beside the program in ../lib/tissueq/ and in " + TISSUEQ_MEDIA_INSTALL_DIR +
              "; TISSUEQ_MEDIA_MODULE names another): " + tried;
  return out;
}

const Loaded& loaded() {
  static const Loaded l = load();  // thread-safe, once
  return l;
}

}  // namespace

Media* media() noexcept {
  try {
    return loaded().media;
  } catch (...) {
    return nullptr;
  }
}

const std::string& media_error() noexcept {
  static const std::string none = "cannot load the image/video module: out of memory";
  try {
    return loaded().error;
  } catch (...) {
    return none;
  }
}

}  // namespace tissueq::hal::video
