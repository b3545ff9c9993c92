#include "optimizers/plugins.hpp"

#include "core/error.hpp"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <system_error>

// Set by optimizers/CMakeLists.txt; the defaults only keep the file compilable alone.
#ifndef DECONFLICT_MODULE_RELDIR
#define DECONFLICT_MODULE_RELDIR "../lib/deconflict"
#endif
#ifndef DECONFLICT_MODULE_INSTALL_DIR
#define DECONFLICT_MODULE_INSTALL_DIR ""
#endif
#ifndef DECONFLICT_MODULE_BUILD_DIR
#define DECONFLICT_MODULE_BUILD_DIR ""
#endif

namespace deconflict {

namespace fs = std::filesystem;

namespace {

struct Loaded {
  std::mutex mutex;
  std::map<std::string, void*> modules;             // by module name
  std::vector<std::string> module_files;            // where each came from
  std::vector<void*> plugin_handles;
  std::vector<fs::path> host_module_dirs;  // add_module_dir()'s
  bool host_global = false;
};

Loaded& loaded() {
  static Loaded l;
  return l;
}

std::string last_dl_error() {
  const char* e = dlerror();
  return e ? e : "unknown reason";
}

// The file of the program or shared library this code was linked into.
std::optional<fs::path> host_file() {
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&load_module), &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) == 0)
    return std::nullopt;
  // The main program's link map has an empty name; dladdr then gives argv[0].
  if (map && map->l_name && map->l_name[0] == '\0') {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) return exe;
  }
  if (info.dli_fname && info.dli_fname[0] != '\0') return fs::path(info.dli_fname);
  return std::nullopt;
}

// A library that loads with RTLD_LOCAL (the Python module) hides its
// symbols from what it loads later: make them global once, so modules and
// plugins bind to this copy of the registry. The main program's are global
// already.
void make_host_global(Loaded& l) {
  if (l.host_global) return;
  l.host_global = true;
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&load_module), &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) == 0)
    return;
  if (map && map->l_name && map->l_name[0] != '\0') dlopen(map->l_name, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL);
}

std::vector<fs::path> module_dirs(const Loaded& l) {
  if (const char* dir = std::getenv("DECONFLICT_MODULE_DIR"); dir && *dir) return {fs::path(dir)};
  std::vector<fs::path> dirs = l.host_module_dirs;
  if (const std::optional<fs::path> host = host_file()) dirs.push_back(host->parent_path() / DECONFLICT_MODULE_RELDIR);
  dirs.emplace_back();  // the bare file name: the run path of the program, LD_LIBRARY_PATH
  for (const char* dir : {DECONFLICT_MODULE_INSTALL_DIR, DECONFLICT_MODULE_BUILD_DIR})
    if (*dir) dirs.emplace_back(dir);
  return dirs;
}

std::string where(const fs::path& dir) { return dir.empty() ? std::string("the run path") : dir.lexically_normal().string(); }

void* open_module(Loaded& l, const std::string& name) {
  const std::string file = "deconflict_" + name + ".so";
  std::string searched;
  for (const fs::path& dir : module_dirs(l)) {
    searched += (searched.empty() ? "" : ", ") + where(dir);
    std::error_code ec;
    if (!dir.empty() && !fs::exists(dir / file, ec)) continue;
    const std::string path = dir.empty() ? file : (dir / file).lexically_normal().string();
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle) {
      char origin[4096] = "";
      l.module_files.push_back(dlinfo(handle, RTLD_DI_ORIGIN, origin) == 0 ? std::string(origin) + "/" + file : path);
      return handle;
    }
    const std::string reason = last_dl_error();
    // A bare name that is not on the run path is "not found", not an error.
    if (!dir.empty()) throw InputError("cannot load the module " + path + ": " + reason);
  }
  throw InputError("the module " + file + " is not installed (looked in " + searched +
                   "; DECONFLICT_MODULE_DIR names its folder)");
}

}  // namespace

void* load_module(const std::string& name) {
  Loaded& l = loaded();
  const std::lock_guard lock(l.mutex);
  if (const auto it = l.modules.find(name); it != l.modules.end()) return it->second;
  make_host_global(l);
  void* handle = open_module(l, name);
  l.modules.emplace(name, handle);
  return handle;
}

void add_module_dir(const std::string& dir) {
  Loaded& l = loaded();
  const std::lock_guard lock(l.mutex);
  l.host_module_dirs.emplace_back(dir);
}

void* module_symbol(const std::string& name, const char* symbol) {
  void* handle = load_module(name);
  dlerror();
  void* address = dlsym(handle, symbol);
  if (!address) throw InputError("the module deconflict_" + name + ".so has no " + symbol + ": " + last_dl_error());
  return address;
}

void load_plugin(const std::string& path) {
  Loaded& l = loaded();
  std::unique_lock lock(l.mutex);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError("plugin " + path + ": no such file");
  make_host_global(l);
  // A name without a '/' would be looked up on the library path, not here.
  const std::string file = fs::path(path).has_parent_path() ? path : "./" + path;
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError("plugin " + path + ": cannot load: " + last_dl_error());
  for (void* h : l.plugin_handles)
    if (h == handle) {
      dlclose(handle);  // drops the reference this call took; the first stays
      return;
    }
  dlerror();
  void* entry = dlsym(handle, "deconflict_register");
  if (!entry) {
    dlclose(handle);
    throw InputError("plugin " + path + ": no extern \"C\" void deconflict_register() in it");
  }
  l.plugin_handles.push_back(handle);
  lock.unlock();  // the registration may itself load a module
  try {
    reinterpret_cast<void (*)()>(entry)();
  } catch (const std::exception& e) {
    throw InputError("plugin " + path + ": " + e.what());
  }
}

void load_plugins(const std::string& list) {
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(':', begin), list.size());
    if (end > begin) load_plugin(list.substr(begin, end - begin));
    begin = end + 1;
  }
}

void load_plugins_from_environment() {
  if (const char* list = std::getenv("DECONFLICT_PLUGINS")) load_plugins(list);
}

std::vector<std::string> loaded_modules() {
  Loaded& l = loaded();
  const std::lock_guard lock(l.mutex);
  return l.module_files;
}

}  // namespace deconflict
