#include "core/experiment/context_generator.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <regex>

#include "core/common/json_params.h"
#include "core/common/param_list.h"
#include "core/model/portable_random.h"

namespace tracer {

using nlohmann::json;

const std::vector<ContextFamily>& ContextFamilies() {
  // The eight families of the heterogeneous benchmark (docs/heterogeneous.md).
  static const std::vector<ContextFamily> kFamilies = {
      {"perlin", "perlin", {"terrain/amplitude_m", "terrain/base_wavelength_m", "terrain/persistence"}},
      {"slope", "slope", {"terrain/slope_rad", "terrain/roughness_m"}},
      {"stairs", "stairs", {"terrain/step_height_m", "terrain/step_depth_m", "terrain/roughness_m"}},
      {"blocks", "blocks", {"terrain/block_height_m", "terrain/block_size_m", "terrain/roughness_m"}},
      {"friction", "flat", {"friction"}},
      {"compliance", "flat", {"contact_stiffness_Npm", "contact_damping_Nspm"}},
      {"payload", "flat", {"payload_kg"}},
      {"patches",
       "flat",
       {"patches/0/x_from_m", "patches/0/x_to_m", "patches/0/friction", "patches/0/contact_stiffness_Npm",
        "patches/0/contact_damping_Nspm"}},
  };
  return kFamilies;
}

namespace {

const std::regex kGeneratorName("[A-Za-z0-9][A-Za-z0-9_.-]*");

// FNV-1a of a name: mixes the generator's name into its seed.
std::uint64_t NameHash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

struct Distribution {
  std::string kind;  ///< uniform | log_uniform | integer
  double lo = 0.0, hi = 0.0;

  double Draw(SplitMix64& rng) const {
    if (kind == "uniform") return lo + (hi - lo) * rng.Uniform01();
    if (kind == "log_uniform") return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * rng.Uniform01());
    return lo + static_cast<double>(rng.UniformBelow(static_cast<std::uint64_t>(hi - lo) + 1));
  }
};

class Expander {
 public:
  Expander(const std::string& file, std::vector<ValidationIssue>* issues) : file_(file), issues_(issues) {}

  void Issue(const std::string& pointer, std::string expected, std::string found) {
    issues_->push_back({file_, pointer, std::move(expected), std::move(found), {}});
  }

  // One distribution object at `p`; false (with an issue) when malformed.
  bool ParseDistribution(const json& j, const std::string& p, bool integer_parameter, Distribution& d) {
    static const std::vector<std::string> kKinds = {"uniform", "log_uniform", "integer"};
    if (!j.is_object() || j.size() != 1 || std::find(kKinds.begin(), kKinds.end(), j.begin().key()) == kKinds.end()) {
      Issue(p, "one of {\"uniform\": [lo, hi]}, {\"log_uniform\": [lo, hi]}, {\"integer\": [lo, hi]}", DescribeJson(j));
      return false;
    }
    d.kind = j.begin().key();
    const json& range = j.begin().value();
    const std::string rp = p + "/" + d.kind;
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number()) {
      Issue(rp, "a range [lo, hi] of two numbers", DescribeJson(range));
      return false;
    }
    d.lo = range[0].get<double>();
    d.hi = range[1].get<double>();
    if (!std::isfinite(d.lo) || !std::isfinite(d.hi)) {
      Issue(rp, "finite bounds", DescribeJson(range));
      return false;
    }
    if (d.kind == "integer") {
      if (d.lo != std::floor(d.lo) || d.hi != std::floor(d.hi) || d.lo < 0 || d.hi > 9.0e15) {
        Issue(rp, "whole bounds from 0 to 9e15", DescribeJson(range));
        return false;
      }
      if (d.lo > d.hi) {
        Issue(rp, "lo ≤ hi (an inverted range draws nothing)", DescribeJson(range));
        return false;
      }
      return true;
    }
    if (integer_parameter) {
      Issue(p, "{\"integer\": [lo, hi]} for a whole-number parameter", DescribeJson(j));
      return false;
    }
    if (!(d.lo < d.hi)) {
      Issue(rp, d.lo == d.hi ? "lo < hi (an empty range; write the value in \"context\" to fix it)"
                             : "lo < hi (an inverted range)",
            DescribeJson(range));
      return false;
    }
    if (d.kind == "log_uniform" && !(d.lo > 0.0)) {
      Issue(rp, "lo > 0 for a log-uniform range", DescribeJson(range));
      return false;
    }
    return true;
  }

  // Sets the value at slash path `path` of `context`, creating objects on
  // the way; an array element must exist (the base context's patches).
  bool Set(json& context, const std::string& path, double value, bool integer, const std::string& p) {
    json* node = &context;
    std::size_t at = 0;
    for (;;) {
      const std::size_t slash = path.find('/', at);
      const std::string token = path.substr(at, slash == std::string::npos ? std::string::npos : slash - at);
      if (node->is_array()) {
        const std::size_t index = std::stoul(token);
        if (index >= node->size()) {
          Issue(p, "a patch " + token + " in the generator's \"context\" to sample into", DescribeJson(*node));
          return false;
        }
        node = &(*node)[index];
      } else {
        if (!node->is_object()) *node = json::object();
        node = &(*node)[token];
      }
      if (slash == std::string::npos) break;
      at = slash + 1;
    }
    *node = integer ? json(static_cast<std::int64_t>(value)) : json(value);
    return true;
  }

  void Expand(json& doc, std::vector<GeneratedContext>& out) {
    const json& gens = doc["context_generators"];
    if (!gens.is_array() || gens.empty()) {
      Issue("/context_generators", "a non-empty array of context generators", DescribeJson(gens));
      return;
    }
    // ExperimentSpec's default seed when absent; the parser reports a bad one.
    const json& seed_json = doc.contains("seed") ? doc["seed"] : json(1);
    const std::uint64_t seed =
        seed_json.is_number_integer() ? static_cast<std::uint64_t>(seed_json.get<std::int64_t>()) : 1;
    json generated = json::array();
    std::vector<std::string> names;
    for (std::size_t g = 0; g < gens.size(); ++g) {
      const std::string p = "/context_generators/" + std::to_string(g);
      const std::size_t before = issues_->size();
      const json& gen = gens[g];
      if (!gen.is_object()) {
        Issue(p, "a generator object {\"family\", \"count\", \"sample\"}", DescribeJson(gen));
        continue;
      }
      for (const auto& [key, value] : gen.items())
        if (key != "family" && key != "name" && key != "count" && key != "sample" && key != "context")
          Issue(p + "/" + EscapePointerToken(key), "one of family, name, count, sample, context",
                "'" + key + "'" + [&] {
                  const std::string hint = DidYouMean(key, {"family", "name", "count", "sample", "context"});
                  return hint.empty() ? std::string() : " (" + hint + ")";
                }());
      const ContextFamily* family = nullptr;
      std::string families;
      for (const ContextFamily& f : ContextFamilies()) {
        families += (families.empty() ? "" : ", ") + f.name;
        if (gen.contains("family") && gen["family"] == f.name) family = &f;
      }
      if (family == nullptr) {
        Issue(p + "/family", "a context family: one of " + families,
              gen.contains("family") ? DescribeJson(gen["family"]) : "nothing");
        continue;
      }
      const std::string name = gen.value("name", family->name);
      if (gen.contains("name") && (!gen["name"].is_string() || !std::regex_match(name, kGeneratorName)))
        Issue(p + "/name", "a name of letters, digits, '_', '-' or '.', starting with a letter or digit",
              DescribeJson(gen["name"]));
      else if (std::find(names.begin(), names.end(), name) != names.end())
        Issue(p + "/name", "a name no other generator of the spec has (its contexts are <name>_<k>)",
              "'" + name + "' again");
      names.push_back(name);
      if (!gen.contains("count") || !gen["count"].is_number_integer() || gen["count"].get<std::int64_t>() < 1 ||
          gen["count"].get<std::int64_t>() > 10000)
        Issue(p + "/count", "a whole number of contexts from 1 to 10000",
              gen.contains("count") ? DescribeJson(gen["count"]) : "nothing");
      json base = {{"terrain", {{"type", family->terrain_type}}}};
      if (gen.contains("context")) {
        if (!gen["context"].is_object()) Issue(p + "/context", "an object: the generated contexts' fixed values",
                                               DescribeJson(gen["context"]));
        else if (gen["context"].contains("name"))
          Issue(p + "/context/name", "no name (the generator names its contexts <name>_<k>)",
                DescribeJson(gen["context"]["name"]));
        else base.merge_patch(gen["context"]);
      }
      if (base["terrain"].value("type", "") != family->terrain_type)
        Issue(p + "/context/terrain/type", "'" + family->terrain_type + "', the terrain of the " + family->name +
                                               " family", DescribeJson(base["terrain"]["type"]));
      std::vector<std::pair<std::string, Distribution>> draws;
      bool seed_sampled = false;
      if (!gen.contains("sample") || !gen["sample"].is_object() || gen["sample"].empty()) {
        Issue(p + "/sample", "an object of parameter paths to distributions (one of " +
                                 fmt::format("{}", fmt::join(family->parameters, ", ")) + ", terrain/seed)",
              gen.contains("sample") ? DescribeJson(gen["sample"]) : "nothing");
      } else {
        for (const auto& [path, dist] : gen["sample"].items()) {
          const std::string sp = p + "/sample/" + EscapePointerToken(path);
          const bool is_seed = path == "terrain/seed";
          if (!is_seed && std::find(family->parameters.begin(), family->parameters.end(), path) ==
                              family->parameters.end()) {
            std::vector<std::string> known = family->parameters;
            known.push_back("terrain/seed");
            const std::string hint = DidYouMean(path, known);
            Issue(sp, "a parameter of the " + family->name + " family: one of " + fmt::format("{}", fmt::join(known, ", ")),
                  "'" + path + "'" + (hint.empty() ? "" : " (" + hint + ")"));
            continue;
          }
          Distribution d;
          if (ParseDistribution(dist, sp, is_seed, d)) draws.emplace_back(path, d);
          seed_sampled = seed_sampled || is_seed;
        }
      }
      if (issues_->size() != before) continue;
      // One stream per generator: its contexts do not move when another
      // generator is added, removed or reordered.
      SplitMix64 rng(SplitMix64::Mix(seed) ^ NameHash(name));
      const auto count = gen["count"].get<std::int64_t>();
      for (std::int64_t k = 1; k <= count; ++k) {
        GeneratedContext made{name, name + "_" + std::to_string(k), json::object()};
        json context = base;
        context["name"] = made.name;
        bool ok = true;
        for (const auto& [path, d] : draws) {
          const double v = d.Draw(rng);
          ok = ok && Set(context, path, v, d.kind == "integer", p + "/sample/" + EscapePointerToken(path));
          made.values[path] = d.kind == "integer" ? json(static_cast<std::int64_t>(v)) : json(v);
        }
        if (!seed_sampled) {
          const auto s = static_cast<std::int64_t>(rng.UniformBelow(1000000000ULL));
          context["terrain"]["seed"] = s;
          made.values["terrain/seed"] = s;
        }
        if (!ok) break;
        generated.push_back(std::move(context));
        out.push_back(std::move(made));
      }
    }
    if (!doc.contains("contexts") || doc["contexts"].is_null()) doc["contexts"] = json::array();
    if (doc["contexts"].is_array())
      for (json& c : generated) doc["contexts"].push_back(std::move(c));
    doc.erase("context_generators");
  }

 private:
  const std::string& file_;
  std::vector<ValidationIssue>* issues_;
};

}  // namespace

std::vector<GeneratedContext> ExpandContextGenerators(json& doc, const std::string& file,
                                                      std::vector<ValidationIssue>* issues) {
  std::vector<GeneratedContext> out;
  if (!doc.is_object() || !doc.contains("context_generators")) return out;
  Expander(file, issues).Expand(doc, out);
  return out;
}

}  // namespace tracer
