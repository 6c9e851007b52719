#pragma once
// Host side of the plugin ABI: finds plugin shared objects, checks their
// handshake and creates layer instances. Libraries are never unloaded while
// the registry or any instance it created is alive.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/layers/layer.h"

namespace tracer {

/// What is recorded with every run about each plugin it loaded.
struct PluginDescriptor {
  std::string name;
  LayerKind layer = LayerKind::kObjective;
  std::string version;
  std::string build_id;
  std::filesystem::path path;  ///< absolute path of the shared object
  std::string sha256;          ///< of the shared object's bytes
};

/// A benchmark offered by a loaded plugin (TracerBench).
struct BenchDescriptor {
  std::string name, description, plugin;
};

/// Owns a layer instance and keeps its library loaded.
template <class T>
using LayerPtr = std::unique_ptr<T, std::function<void(Layer*)>>;

class PluginRegistry {
 public:
  /// Default search path: each entry of $TRACER_PLUGIN_PATH (colon-
  /// separated), then the executable's own plugin folder: the install
  /// prefix's when the executable is installed, else the build tree's.
  static std::vector<std::filesystem::path> DefaultSearchPath();

  explicit PluginRegistry(std::vector<std::filesystem::path> search_path = DefaultSearchPath());
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// Loads and checks one shared object (symbol, ABI, size, layer, interface
  /// version, unique name). Throws PluginError naming the file, the field,
  /// expected and actual. Loading the same file twice is a no-op.
  const PluginDescriptor& LoadFile(const std::filesystem::path& file);

  /// Loads every `tracer_*.so` in the search path. Returns the problems
  /// found (one message per broken file, and one per plugin name offered by
  /// two files, which Resolve then refuses) instead of throwing, so one bad
  /// file does not hide the others.
  std::vector<std::string> DiscoverAll();

  /// Finds a plugin by name and layer: `explicit_path` when given, else
  /// `tracer_<name>.so` on the search path (or already loaded). Throws
  /// PluginError when not found (listing the folders searched and naming
  /// TRACER_PLUGIN_PATH), when two files on the search path offer the name,
  /// or when the plugin is of another layer.
  const PluginDescriptor& Resolve(const std::string& name, LayerKind layer,
                                  const std::optional<std::filesystem::path>& explicit_path = std::nullopt);

  /// Creates an instance. Exceptions from the plugin's constructor become a
  /// PluginError naming the plugin and file.
  LayerPtr<Layer> Create(const std::string& name);

  template <class T>
  LayerPtr<T> CreateAs(const std::string& name) {
    LayerPtr<Layer> base = Create(name);
    T* typed = dynamic_cast<T*>(base.get());
    if (typed == nullptr) ThrowWrongType(name, T::kKind);
    auto deleter = base.get_deleter();
    base.release();
    return LayerPtr<T>(typed, std::move(deleter));
  }

  /// The benchmarks of every loaded plugin (call DiscoverAll first).
  std::vector<BenchDescriptor> Benches() const;
  /// Runs the benchmark `name` with `options_json`; returns its result JSON
  /// text. Throws PluginError when no loaded plugin offers it (naming those
  /// that exist) or when the benchmark reports an error.
  std::string RunBench(const std::string& name, const std::string& options_json) const;

  /// Every loaded plugin, by name.
  std::vector<PluginDescriptor> Loaded() const;
  /// Names of loaded plugins of one layer (for did-you-mean messages).
  std::vector<std::string> NamesOf(LayerKind layer) const;
  const std::vector<std::filesystem::path>& search_path() const { return search_path_; }

  /// Whether a folder of the search path holds a plugin file of `file`'s
  /// name other than `file` itself (another build or install of it), which
  /// Resolve would then find beside it.
  bool SearchPathOffersAnotherThan(const std::filesystem::path& file) const;

 private:
  /// Every `file_name` in the search path's folders, canonical, each once.
  std::vector<std::filesystem::path> OnSearchPath(const std::string& file_name) const;
  struct Entry;
  [[noreturn]] void ThrowWrongType(const std::string& name, LayerKind wanted) const;

  std::vector<std::filesystem::path> search_path_;
  std::map<std::string, std::shared_ptr<Entry>> by_name_;
  std::map<std::filesystem::path, std::string> name_by_path_;
  /// Names offered by two files on the search path (first two seen).
  std::map<std::string, std::pair<std::filesystem::path, std::filesystem::path>> duplicates_;
};

}  // namespace tracer
