#include "core/plugin/registry.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "core/common/error.h"
#include "core/common/search_path.h"
#include "core/common/sha256.h"
#include "core/plugin/plugin_abi.h"

namespace tracer {

namespace fs = std::filesystem;

// A loaded library. The handle is closed only when the registry and every
// instance created from it are gone (instances hold a shared_ptr to it).
struct PluginRegistry::Entry {
  PluginDescriptor descriptor;
  void* handle = nullptr;
  const TracerPluginInfo* info = nullptr;
  ~Entry() {
    if (handle != nullptr) dlclose(handle);
  }
};

namespace {

std::string Field(const fs::path& file, const std::string& field, const std::string& expected,
                  const std::string& actual) {
  std::ostringstream os;
  os << file.string() << ": plugin field '" << field << "': expected " << expected << ", found " << actual;
  return os.str();
}

bool IsLayer(std::uint32_t v) { return v >= 1 && v <= 4; }

}  // namespace

std::vector<fs::path> PluginRegistry::DefaultSearchPath() {
  std::vector<fs::path> path = PathsFromEnvironment("TRACER_PLUGIN_PATH");
  // Then the executable's own plugin folder, one of two: an installed tracer
  // (<prefix>/bin/tracer, found from the running executable so an installed
  // tree stays relocatable) uses <prefix>/lib/tracer/plugins; only a tracer
  // without one (the build tree's) uses the build folder. So an installed
  // tracer never picks up a source tree's build, and the two never both
  // offer the same plugin.
#ifdef TRACER_INSTALL_PLUGIN_DIR
  if (const std::optional<fs::path> installed = InstalledFolder(TRACER_INSTALL_PLUGIN_DIR)) {
    path.push_back(*installed);
    return path;
  }
#endif
#ifdef TRACER_BUILD_PLUGIN_DIR
  path.emplace_back(TRACER_BUILD_PLUGIN_DIR);
#endif
  return path;
}

PluginRegistry::PluginRegistry(std::vector<fs::path> search_path) : search_path_(std::move(search_path)) {}

PluginRegistry::~PluginRegistry() = default;

const PluginDescriptor& PluginRegistry::LoadFile(const fs::path& file_in) {
  std::error_code ec;
  fs::path file = fs::weakly_canonical(fs::absolute(file_in), ec);
  if (ec) file = fs::absolute(file_in);
  if (auto it = name_by_path_.find(file); it != name_by_path_.end()) return by_name_.at(it->second)->descriptor;
  if (!fs::exists(file)) throw PluginError(file.string() + ": plugin file does not exist");

  auto entry = std::make_shared<Entry>();
  // RTLD_LOCAL: two plugins may define the same internal symbols without clashing.
  entry->handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (entry->handle == nullptr) {
    const char* why = dlerror();
    throw PluginError(file.string() + ": cannot load shared object: " + (why ? why : "unknown error"));
  }
  void* sym = dlsym(entry->handle, TRACER_PLUGIN_INFO_SYMBOL);
  if (sym == nullptr)
    throw PluginError(Field(file, "symbol", std::string("exported symbol '") + TRACER_PLUGIN_INFO_SYMBOL + "'",
                            "no such symbol"));
  const TracerPluginInfo* info = reinterpret_cast<TracerPluginInfoFn>(sym)();
  if (info == nullptr) throw PluginError(Field(file, "symbol", "a non-null TracerPluginInfo", "null"));
  if (info->abi_version != TRACER_PLUGIN_ABI_VERSION)
    throw PluginError(Field(file, "abi_version", std::to_string(TRACER_PLUGIN_ABI_VERSION),
                            std::to_string(info->abi_version)));
  if (info->info_size != sizeof(TracerPluginInfo))
    throw PluginError(Field(file, "info_size", std::to_string(sizeof(TracerPluginInfo)),
                            std::to_string(info->info_size)));
  if (!IsLayer(info->layer))
    throw PluginError(Field(file, "layer", "1 (objective), 2 (interaction), 3 (strategy) or 4 (execution)",
                            std::to_string(info->layer)));
  const auto layer = static_cast<LayerKind>(info->layer);
  if (info->interface_version != InterfaceVersion(layer))
    throw PluginError(Field(file, "interface_version",
                            std::to_string(InterfaceVersion(layer)) + " for the " + ToString(layer) + " interface",
                            std::to_string(info->interface_version)));
  if (info->name == nullptr || info->name[0] == '\0')
    throw PluginError(Field(file, "name", "a non-empty name", "empty"));
  if (info->create == nullptr || info->destroy == nullptr)
    throw PluginError(Field(file, "create/destroy", "both function pointers set", "null"));
  if (info->n_benches > 0 && info->benches == nullptr)
    throw PluginError(Field(file, "benches", "a table of n_benches entries", "null"));
  const std::string name = info->name;
  if (auto it = by_name_.find(name); it != by_name_.end()) {
    duplicates_.emplace(name, std::make_pair(it->second->descriptor.path, file));
    throw PluginError(Field(file, "name", "a name not already registered",
                            "'" + name + "', already loaded from " + it->second->descriptor.path.string()));
  }

  entry->info = info;
  entry->descriptor.name = name;
  entry->descriptor.layer = layer;
  entry->descriptor.version = info->version ? info->version : "";
  entry->descriptor.build_id = info->build_id ? info->build_id : "";
  entry->descriptor.path = file;
  entry->descriptor.sha256 = Sha256FileHex(file);
  by_name_[name] = entry;
  name_by_path_[file] = name;
  return entry->descriptor;
}

namespace {

// Every tracer_<name>.so in `dir`, sorted (a deterministic order).
std::vector<fs::path> PluginFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string fname = e.path().filename().string();
    if (e.is_regular_file() && fname.rfind("tracer_", 0) == 0 && e.path().extension() == ".so")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string TwoFiles(const std::string& name, const fs::path& a, const fs::path& b) {
  return "plugin '" + name + "' is offered by two files, " + a.string() + " and " + b.string() +
         ": remove one, or change TRACER_PLUGIN_PATH so that only one is on the search path";
}

}  // namespace

std::vector<std::string> PluginRegistry::DiscoverAll() {
  std::vector<std::string> problems;
  for (const fs::path& dir : search_path_)
    for (const fs::path& f : PluginFiles(dir)) {
      try {
        LoadFile(f);
      } catch (const PluginError& e) {
        problems.emplace_back(e.what());
      }
    }
  for (const auto& [name, files] : duplicates_) problems.push_back(TwoFiles(name, files.first, files.second));
  return problems;
}

std::vector<fs::path> PluginRegistry::OnSearchPath(const std::string& file_name) const {
  std::vector<fs::path> found;
  for (const fs::path& dir : search_path_) {
    const fs::path candidate = dir / file_name;
    std::error_code ec;
    if (fs::exists(candidate, ec)) {
      const fs::path c = fs::weakly_canonical(candidate, ec);
      if (std::find(found.begin(), found.end(), c) == found.end()) found.push_back(c);
    }
  }
  return found;
}

bool PluginRegistry::SearchPathOffersAnotherThan(const fs::path& file) const {
  std::error_code ec;
  const fs::path self = fs::weakly_canonical(file, ec);
  for (const fs::path& f : OnSearchPath(file.filename().string()))
    if (f != self) return true;
  return false;
}

const PluginDescriptor& PluginRegistry::Resolve(const std::string& name, LayerKind layer,
                                                const std::optional<fs::path>& explicit_path) {
  const PluginDescriptor* found = nullptr;
  if (explicit_path) {
    // An explicit file always counts: it must exist, and a different file of
    // the same name already loaded is a duplicate (LoadFile checks both).
    found = &LoadFile(*explicit_path);
    if (found->name != name)
      throw PluginError(Field(found->path, "name", "'" + name + "' (as named in the spec)", "'" + found->name + "'"));
  } else {
    if (auto d = duplicates_.find(name); d != duplicates_.end())
      throw PluginError(TwoFiles(name, d->second.first, d->second.second));
    // Every file of that name on the search path: two are an error, not a
    // silent precedence.
    const std::vector<fs::path> candidates = OnSearchPath("tracer_" + name + ".so");
    if (candidates.size() > 1) throw PluginError(TwoFiles(name, candidates[0], candidates[1]));
    if (auto it = by_name_.find(name); it != by_name_.end()) {
      found = &it->second->descriptor;
    } else if (!candidates.empty()) {
      found = &LoadFile(candidates[0]);
    } else {
      std::ostringstream os;
      os << "no " << ToString(layer) << " plugin named '" << name << "' (looked for tracer_" << name
         << ".so in:";
      for (const auto& d : search_path_) os << " " << d.string();
      os << "; folders in TRACER_PLUGIN_PATH, colon-separated, are searched first)";
      throw PluginError(os.str());
    }
  }
  if (found->layer != layer)
    throw PluginError(Field(found->path, "layer", std::string(ToString(layer)) + " (plugin '" + name + "')",
                            ToString(found->layer)));
  return *found;
}

LayerPtr<Layer> PluginRegistry::Create(const std::string& name) {
  auto it = by_name_.find(name);
  if (it == by_name_.end()) throw PluginError("plugin '" + name + "' is not loaded");
  std::shared_ptr<Entry> entry = it->second;
  Layer* raw = nullptr;
  try {
    raw = entry->info->create();
  } catch (const std::exception& e) {
    throw PluginError(entry->descriptor.path.string() + ": plugin '" + name + "' constructor threw: " + e.what());
  } catch (...) {
    throw PluginError(entry->descriptor.path.string() + ": plugin '" + name + "' constructor threw a non-standard exception");
  }
  if (raw == nullptr) throw PluginError(entry->descriptor.path.string() + ": plugin '" + name + "' create() returned null");
  if (static_cast<std::uint32_t>(raw->kind()) != entry->info->layer) {
    entry->info->destroy(raw);
    throw PluginError(Field(entry->descriptor.path, "layer", "instance of the declared layer", "a different layer"));
  }
  return LayerPtr<Layer>(raw, [entry](Layer* p) { entry->info->destroy(p); });
}

std::vector<BenchDescriptor> PluginRegistry::Benches() const {
  std::vector<BenchDescriptor> out;
  for (const auto& [n, e] : by_name_)
    for (std::uint32_t i = 0; i < e->info->n_benches; ++i) {
      const TracerBench& b = e->info->benches[i];
      out.push_back({b.name ? b.name : "", b.description ? b.description : "", n});
    }
  return out;
}

std::string PluginRegistry::RunBench(const std::string& name, const std::string& options_json) const {
  std::string known;
  for (const auto& [n, e] : by_name_)
    for (std::uint32_t i = 0; i < e->info->n_benches; ++i) {
      const TracerBench& b = e->info->benches[i];
      if (b.name == nullptr || b.run == nullptr) continue;
      if (name != b.name) {
        known += (known.empty() ? "" : ", ") + std::string(b.name);
        continue;
      }
      char* raw = b.run(options_json.c_str());
      if (raw == nullptr) throw PluginError(e->descriptor.path.string() + ": benchmark '" + name + "' returned nothing");
      std::string out(raw);
      std::free(raw);
      return out;
    }
  throw PluginError("no plugin offers a benchmark named '" + name + "' (plugin benchmarks: " +
                    (known.empty() ? "none" : known) + "; built in: sim)");
}

std::vector<PluginDescriptor> PluginRegistry::Loaded() const {
  std::vector<PluginDescriptor> out;
  for (const auto& [n, e] : by_name_) out.push_back(e->descriptor);
  return out;
}

std::vector<std::string> PluginRegistry::NamesOf(LayerKind layer) const {
  std::vector<std::string> out;
  for (const auto& [n, e] : by_name_)
    if (e->descriptor.layer == layer) out.push_back(n);
  return out;
}

void PluginRegistry::ThrowWrongType(const std::string& name, LayerKind wanted) const {
  const auto& d = by_name_.at(name)->descriptor;
  throw PluginError(Field(d.path, "layer", ToString(wanted), ToString(d.layer)));
}

}  // namespace tracer
