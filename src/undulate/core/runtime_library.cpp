#include "undulate/core/runtime_library.hpp"

#include <dlfcn.h>

namespace undulate {

std::optional<RuntimeLibrary> RuntimeLibrary::open(const std::string& file, bool global,
                                                   std::string& error) {
  void* handle = dlopen(file.c_str(), RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
  if (handle == nullptr) {
    const char* why = dlerror();
    error = why != nullptr ? why : file + ": dlopen failed";
    return std::nullopt;
  }
  return RuntimeLibrary(handle);
}

void* RuntimeLibrary::address(void* handle, const char* name) {
  return dlsym(handle != nullptr ? handle : RTLD_DEFAULT, name);
}

}  // namespace undulate
