#include "optim/plugin_loader.h"

#include <dlfcn.h>
#include <unistd.h>

namespace dribble {

std::string ExecutableDirectory() {
  std::string path(4096, '\0');
  const ssize_t n = readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (n <= 0) return "./";
  path.resize(static_cast<std::size_t>(n));
  return path.substr(0, path.rfind('/') + 1);
}

void* LoadPluginSymbol(const std::vector<std::string>& paths, const char* symbol,
                       std::string* errors) {
  for (const std::string& path : paths) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      *errors += std::string("\n  ") + dlerror();
      continue;
    }
    if (void* found = dlsym(handle, symbol)) return found;
    *errors += "\n  " + path + ": no " + symbol;
  }
  return nullptr;
}

}  // namespace dribble
