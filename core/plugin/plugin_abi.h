#pragma once
// Plugin side of the TRACER plugin ABI (gz-plugin model): each shared object
// holds exactly one plugin and exports exactly one extern "C" symbol,
// `tracer_plugin_info`, returning a pointer to a TracerPluginInfo. The host
// (core/plugin/registry.h) checks, in order: symbol present, ABI version,
// info size, layer, interface version, unique name.
//
// Usage, in the plugin's .cc file:
//   class MyStrategy final : public tracer::StrategyLayer { ... };
//   TRACER_REGISTER_PLUGIN(MyStrategy, "my_strategy", "1.0.0")

#include <cstdint>
#include <type_traits>

#include "core/layers/layer.h"

/// Bumped when TracerPluginInfo's layout or meaning changes.
/// 2: optional benchmarks (`benches`, `n_benches`).
/// 3: InteractionLayer::DoPredict (a new virtual: older plugins' vtables differ).
/// 4: TrainableStrategy::UntrainedNetwork takes the action space.
/// 5: ContextFeatures carries the lowest friction and largest compliance.
/// 6: Layer holds the signals a plugin emits (EmitSignal).
/// 7: ParamVisitor visits optional numbers (a new virtual).
#define TRACER_PLUGIN_ABI_VERSION 7u

namespace tracer {

/// Version of each layer interface; bumped when that layer's virtuals
/// change (the plugin ABI above counts what every plugin shares).
constexpr std::uint32_t InterfaceVersion(LayerKind k) {
  switch (k) {
    case LayerKind::kObjective: return 2;    // 2: ContextFeatures' lowest friction and largest compliance
    case LayerKind::kInteraction: return 2;  // 2: DoPredict
    case LayerKind::kStrategy: return 3;     // 2: TrainableStrategy's action space; 3: ThetaBounds
    case LayerKind::kExecution: return 1;
  }
  return 0;
}

}  // namespace tracer

extern "C" {

/// A benchmark a plugin offers, run by `tracer bench NAME`: the host links
/// no plugin internals (an Execution plugin's solver, say), so a plugin
/// measures itself. `run` gets the options as JSON text ({"robot": URDF
/// path, "seconds": s, "repeats": n}; any may be absent) and returns
/// malloc'd JSON text the host frees with free(): {"figures": {...},
/// "summary": "one line"} or {"error": "why"}. It must not throw.
struct TracerBench {
  const char* name;
  const char* description;
  char* (*run)(const char* options_json);
};

/// The one record a plugin exports. The first two fields never move so a
/// host can reject any future layout safely.
struct TracerPluginInfo {
  std::uint32_t abi_version;        ///< TRACER_PLUGIN_ABI_VERSION at build time
  std::uint32_t info_size;          ///< sizeof(TracerPluginInfo) at build time
  std::uint32_t layer;              ///< tracer::LayerKind
  std::uint32_t interface_version;  ///< tracer::InterfaceVersion(layer) at build time
  const char* name;                 ///< unique plugin name, used in specs
  const char* version;              ///< plugin's own semantic version
  const char* build_id;             ///< set by tracer_add_plugin at build time
  tracer::Layer* (*create)();       ///< new instance; may throw
  void (*destroy)(tracer::Layer*);  ///< deletes an instance made by create
  const TracerBench* benches;       ///< optional benchmarks, may be null
  std::uint32_t n_benches;          ///< entries in `benches`
};

/// Signature of the exported symbol.
typedef const TracerPluginInfo* (*TracerPluginInfoFn)();
}

#define TRACER_PLUGIN_INFO_SYMBOL "tracer_plugin_info"

#ifndef TRACER_PLUGIN_BUILD_ID
#define TRACER_PLUGIN_BUILD_ID "unknown"
#endif

/// Registers `Class` (which must derive from exactly one layer interface) as
/// this shared object's plugin.
#define TRACER_REGISTER_PLUGIN(Class, NAME, VERSION) TRACER_REGISTER_PLUGIN_WITH_BENCHES(Class, NAME, VERSION, nullptr, 0)

/// The same, with `N_BENCHES` benchmarks in the array `BENCHES` (TracerBench[]).
#define TRACER_REGISTER_PLUGIN_WITH_BENCHES(Class, NAME, VERSION, BENCHES, N_BENCHES)        \
  static_assert(std::is_base_of_v<::tracer::Layer, Class>,                                 \
                #Class " must derive from a TRACER layer interface");                      \
  static_assert(!std::is_abstract_v<Class>, #Class " must implement every Do* method");     \
  extern "C" __attribute__((visibility("default"))) const TracerPluginInfo*                \
  tracer_plugin_info() {                                                                   \
    static const TracerPluginInfo info{                                                    \
        TRACER_PLUGIN_ABI_VERSION,                                                         \
        static_cast<std::uint32_t>(sizeof(TracerPluginInfo)),                              \
        static_cast<std::uint32_t>(Class::kKind),                                          \
        ::tracer::InterfaceVersion(Class::kKind),                                          \
        NAME,                                                                              \
        VERSION,                                                                           \
        TRACER_PLUGIN_BUILD_ID,                                                            \
        []() -> ::tracer::Layer* { return new Class(); },                                  \
        [](::tracer::Layer* p) { delete p; },                                              \
        BENCHES,                                                                           \
        static_cast<std::uint32_t>(N_BENCHES)};                                            \
    return &info;                                                                          \
  }
