// Plugin libraries named by a pipeline's "plugins" (docs/adding-a-force.md): each is opened
// once per process and must register at least one new module name. Declared in Pipeline.h.
#include <dlfcn.h>
#include <fmt/format.h>

#include <filesystem>
#include <set>

#include "engine/Pipeline.h"
#include "engine/Registry.h"

namespace dysmal {

namespace fs = std::filesystem;

void load_plugins(const std::vector<std::string>& files, const std::string& config_dir,
                  const std::string& path) {
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::string file = files[i];
    if (fs::path(file).is_relative() && !config_dir.empty() && !fs::exists(file))
      file = (fs::path(config_dir) / file).string();
    // A plugin this process accepted before (a second pipeline, the tests) is not loaded again:
    // its modules are registered already. Anything else must register at least one module.
    static std::set<void*> accepted;
    if (void* h = dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD)) {
      const bool known = accepted.count(h) > 0;
      dlclose(h);
      if (known) continue;
    }
    const auto before = duplicate_registrations();
    const auto modules_before = registered_modules();
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!handle) {
      const char* err = dlerror();
      throw ConfigError(fmt::format("{}[{}]", path, i),
                        fmt::format("cannot load plugin \"{}\": {}", file, err ? err : "unknown"));
    }
    const auto after = duplicate_registrations();
    if (after != before)
      throw ConfigError(
          fmt::format("{}[{}]", path, i),
          fmt::format("plugin \"{}\" registers a module name that already exists", file));
    if (registered_modules() == modules_before)
      throw ConfigError(fmt::format("{}[{}]", path, i),
                        fmt::format("\"{}\" registers no module: not a dysmal plugin "
                                    "(docs/adding-a-force.md)",
                                    file));
    accepted.insert(handle);
  }
}

}  // namespace dysmal
