#include "core/experiment/spec.h"

#include "core/experiment/context_generator.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/common/error.h"
#include "core/common/input_file.h"
#include "core/common/json_file.h"
#include "core/common/param_list.h"
#include "core/common/search_path.h"
#include "core/common/sha256.h"
#include "core/common/json_params.h"
#include "core/layers/theta.h"
#include "core/model/robot_meshes.h"
#include "core/records/role.h"
#include "core/model/robot_model.h"
#include "core/plugin/registry.h"
#include "core/trial/trial.h"

namespace tracer {

using nlohmann::json;
namespace fs = std::filesystem;

std::vector<fs::path> RobotSearchPath() {
  std::vector<fs::path> path = PathsFromEnvironment("TRACER_ROBOT_PATH");
  // As for plugins (PluginRegistry::DefaultSearchPath): an installed tracer
  // uses its own robot files, never a source tree's.
  path.push_back(InstalledFolder(TRACER_INSTALL_ROBOT_DIR).value_or(fs::path(TRACER_SOURCE_ROBOT_DIR)));
  return path;
}

namespace {

// "go2": a robot named, to be looked up in RobotSearchPath(); "robots/go2.urdf"
// or "go2.urdf": a path relative to the spec.
bool IsRobotName(const std::string& robot) {
  return robot.find('/') == std::string::npos && !(robot.size() >= 5 && robot.substr(robot.size() - 5) == ".urdf");
}

const std::regex kNamePattern("[A-Za-z0-9][A-Za-z0-9_.-]*");

std::string LineColumn(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

class SpecParser {
 public:
  SpecParser(std::string file, fs::path dir, PluginRegistry& registry, SpecKind kind)
      : file_(std::move(file)), dir_(std::move(dir)), registry_(registry), kind_(kind) {}

  void Parse(const json& doc, ExperimentSpec& spec);
  std::vector<ValidationIssue>& issues() { return issues_; }

 private:
  void Issue(const std::string& pointer, std::string expected, std::string found, std::string hint = {}) {
    issues_.push_back({file_, pointer, std::move(expected), std::move(found), std::move(hint)});
  }
  // Validates a {"plugin", "path", "params"} object and the plugin's params.
  PluginChoice ParsePluginChoice(const json* j, const std::string& pointer, LayerKind layer);
  // The objective, interaction and strategy choices of an object (a
  // condition, or a training spec's top level).
  void ParseLayerChoices(const json& obj, const std::string& pointer, ConditionSpec& out);
  void CheckStrategy(ConditionSpec& cond, const std::string& pointer);
  void ParseContexts(const json& doc, ExperimentSpec& spec);
  void ParseConditions(const json& doc, ExperimentSpec& spec);
  bool CheckName(const json& obj, const std::string& pointer, std::set<std::string>& seen, std::string& out);

  std::string file_;
  fs::path dir_;
  PluginRegistry& registry_;
  SpecKind kind_;
  std::vector<ValidationIssue> issues_;
  std::unique_ptr<RobotModel> robot_;
  LayerConfig layer_config_;

 public:
  std::vector<InputFile> input_files_;
  std::map<std::string, std::string> plugin_sha256_;
};

bool SpecParser::CheckName(const json& obj, const std::string& pointer, std::set<std::string>& seen,
                           std::string& out) {
  auto it = obj.find("name");
  if (it == obj.end()) {
    Issue(pointer + "/name", "required key 'name'", "nothing");
    return false;
  }
  if (!it->is_string()) {
    Issue(pointer + "/name", "a string", DescribeJson(*it));
    return false;
  }
  out = it->get<std::string>();
  if (!std::regex_match(out, kNamePattern)) {
    Issue(pointer + "/name", "a name of letters, digits, '_', '-' or '.'", DescribeJson(*it));
    return false;
  }
  if (!seen.insert(out).second) {
    Issue(pointer + "/name", "a unique name", "duplicate '" + out + "'");
    return false;
  }
  return true;
}

PluginChoice SpecParser::ParsePluginChoice(const json* j, const std::string& pointer, LayerKind layer) {
  PluginChoice choice;
  choice.pointer = pointer;
  if (j == nullptr) {
    Issue(pointer, std::string("a ") + ToString(layer) + " plugin choice {\"plugin\": NAME, \"params\": {...}}",
          "nothing");
    return choice;
  } else if (j->is_string()) {
    choice.plugin = j->get<std::string>();  // shorthand: "strategy": "constant"
  } else if (j->is_object()) {
    for (const auto& [key, val] : j->items()) {
      if (key == "plugin") {
        if (val.is_string()) choice.plugin = val.get<std::string>();
        else Issue(pointer + "/plugin", "a plugin name (string)", DescribeJson(val));
      } else if (key == "path") {
        if (val.is_string()) choice.path = dir_ / val.get<std::string>();
        else Issue(pointer + "/path", "a path to a plugin shared object (string)", DescribeJson(val));
      } else if (key == "params") {
        if (val.is_object()) choice.params = val;
        else Issue(pointer + "/params", "an object of plugin parameters", DescribeJson(val));
      } else {
        Issue(pointer + "/" + EscapePointerToken(key), "one of 'plugin', 'path', 'params'", "unknown key '" + key + "'",
              DidYouMean(key, {"plugin", "path", "params"}));
      }
    }
    if (!j->contains("plugin")) Issue(pointer + "/plugin", "required key 'plugin'", "nothing");
  } else {
    Issue(pointer, std::string("a ") + ToString(layer) + " plugin choice (object or name)", DescribeJson(*j));
    return choice;
  }
  if (choice.plugin.empty()) return choice;

  try {
    plugin_sha256_[choice.plugin] = registry_.Resolve(choice.plugin, layer, choice.path).sha256;
  } catch (const PluginError& e) {
    const auto names = registry_.NamesOf(layer);
    std::string expected = std::string("the name of an available ") + ToString(layer) + " plugin";
    if (!names.empty()) {
      expected += " (";
      for (std::size_t i = 0; i < names.size(); ++i) expected += (i ? ", " : "") + names[i];
      expected += ")";
    }
    Issue(pointer + (j != nullptr && j->is_object() ? "/plugin" : ""), expected,
          "'" + choice.plugin + "': " + e.what(), DidYouMean(choice.plugin, names));
    return choice;
  }

  // The plugin validates its own params through its visitor.
  try {
    LayerPtr<Layer> instance = registry_.Create(choice.plugin);
    const std::size_t before = issues_.size();
    JsonParamReader reader(&choice.params, file_, pointer + "/params", &issues_);
    reader.ResolveFilesAgainst(dir_);
    instance->VisitParams(reader);
    reader.ReportUnknownKeys();
    for (const auto& f : reader.files()) input_files_.push_back({f.pointer, f.path, Sha256FileHex(f.path)});
    if (issues_.size() == before && robot_ != nullptr) {
      try {
        instance->Configure(layer_config_);
      } catch (const std::exception& e) {
        Issue(pointer + "/params", std::string("parameters the ") + choice.plugin + " plugin can configure with",
              e.what());
      }
    }
  } catch (const PluginError& e) {
    Issue(pointer + "/plugin", "a plugin that can be instantiated", e.what());
  }
  return choice;
}

void SpecParser::Parse(const json& doc, ExperimentSpec& spec) {
  if (!doc.is_object()) {
    Issue("", "a JSON object at the top level", DescribeJson(doc));
    return;
  }
  JsonParamReader top(&doc, file_, "", &issues_);
  std::string robot;
  top.Visit({.name = "name", .description = "experiment name", .required = true}, spec.name, {});
  top.Visit({.name = "description", .description = "free text"}, spec.description, {});
  top.Visit({"seed", "", "experiment seed; every episode seed derives from it", 0, 9.0e15}, spec.seed);
  top.Visit({.name = "robot", .description = "robot URDF, relative to the spec, or a robot name (go2, aliengo) found in the robot folders", .required = true}, robot, {});
  top.Visit({"repeats", "", "episodes per (condition, context)", 1, 1000}, spec.repeats);
  top.BeginGroup("task", "the point-goal task");
  spec.task.VisitParams(top);
  top.EndGroup();
  top.BeginGroup("timing", "time steps");
  spec.timing.VisitParams(top);
  top.EndGroup();
  // Structured members validated below; mark them known for the unknown-key check.
  for (const char* k : {"execution", "contexts", "context_defaults", "conditions", "condition_defaults"}) top.MarkKnown(k);
  if (kind_ == SpecKind::kTraining)
    for (const char* k : {"training", "objective", "interaction", "strategy"}) top.MarkKnown(k);
  top.BeginGroup("metrics", "cost constants (docs/metrics.md)");
  spec.metrics.VisitParams(top);
  top.EndGroup();
  top.ReportUnknownKeys();
  // The name makes file names (results/<name>.sqlite) and job names.
  if (!spec.name.empty() && !std::regex_match(spec.name, kNamePattern))
    Issue("/name", "a name of letters, digits, '_', '-' or '.', starting with a letter or digit",
          DescribeJson(json(spec.name)));
  if (!(spec.metrics.v_unsafe_mps > spec.metrics.v_db_mps))
    Issue("/metrics/v_unsafe_mps", "a value above metrics.v_db_mps", FormatReal(spec.metrics.v_unsafe_mps));

  // Robot first: plugins are configured against it.
  if (doc.contains("robot") && robot.empty() && doc["robot"].is_string())
    Issue("/robot", "a robot URDF path relative to the spec, or a robot name (go2, aliengo)", "an empty string");
  if (!robot.empty() && IsRobotName(robot)) {
    const std::vector<fs::path> folders = RobotSearchPath();
    // The first folder holding anything of that name wins; what it holds
    // must then pass the input-file rule below (a FIFO or a directory
    // named go2.urdf is an error, not a reason to look further).
    for (const fs::path& folder : folders) {
      std::error_code ec;
      if (fs::symlink_status(folder / (robot + ".urdf"), ec).type() != fs::file_type::not_found) {
        spec.robot = folder / (robot + ".urdf");
        break;
      }
    }
    if (spec.robot.empty()) {
      std::string searched;
      for (const fs::path& folder : folders) searched += (searched.empty() ? "" : ", ") + folder.string();
      Issue("/robot",
            "a robot URDF path relative to the spec, or the name of a robot file (<name>.urdf) in " + searched +
                " (TRACER_ROBOT_PATH, colon-separated, is searched first)",
            "'" + robot + "'");
      robot.clear();
    }
  } else if (!robot.empty()) {
    spec.robot = dir_ / robot;
  }
  if (!robot.empty()) {
    if (const std::string problem = InputFileProblem(spec.robot); !problem.empty()) {
      Issue("/robot", "a robot URDF: a regular file of at most " + std::to_string(kMaxInputFileBytes >> 20) + " MiB",
            "'" + robot + "' (" + spec.robot.string() + "): " + problem);
    } else try {
      input_files_.push_back({"/robot", spec.robot, Sha256FileHex(spec.robot)});
      robot_ = std::make_unique<RobotModel>(RobotModel::FromUrdfFile(spec.robot));
      // Meshes the replay page may embed belong to the experiment's inputs.
      try {
        for (const MeshReference& m : ResolveMeshReferences(json_io::ReadText(spec.robot, "the robot file"), spec.robot))
          if (!m.file.empty()) input_files_.push_back({MeshPointer(m.uri), m.file, Sha256FileHex(m.file)});
      } catch (const InputError& e) {
        Issue("/robot", "mesh files inside the robot's package folders, each at most " +
                            std::to_string(kMaxMeshFileBytes >> 20) + " MiB", e.what());
      }
      layer_config_.robot = robot_.get();
      layer_config_.dt_sim_s = spec.timing.dt_sim_s;
      layer_config_.dt_decision_s = spec.timing.dt_decision_s;
      layer_config_.spec_dir = dir_;
      layer_config_.training = kind_ == SpecKind::kTraining;
    } catch (const InputError& e) {
      Issue("/robot", "a readable robot URDF", e.what());
    }
  }
  {
    // The episode loop runs a whole number of physics steps per decision.
    const double ratio = spec.timing.dt_decision_s / spec.timing.dt_sim_s;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
      Issue("/timing/dt_decision_s", "a whole multiple of dt_sim_s (" + FormatReal(spec.timing.dt_sim_s) + " s)",
            FormatReal(spec.timing.dt_decision_s));
  }

  spec.execution = ParsePluginChoice(doc.contains("execution") ? &doc["execution"] : nullptr, "/execution",
                                     LayerKind::kExecution);
  ParseContexts(doc, spec);
  ParseConditions(doc, spec);
}

void SpecParser::ParseLayerChoices(const json& obj, const std::string& pointer, ConditionSpec& out) {
  auto member = [&](const char* key) { return obj.contains(key) ? &obj[key] : nullptr; };
  out.objective = ParsePluginChoice(member("objective"), pointer + "/objective", LayerKind::kObjective);
  out.interaction = ParsePluginChoice(member("interaction"), pointer + "/interaction", LayerKind::kInteraction);
  out.strategy = ParsePluginChoice(member("strategy"), pointer + "/strategy", LayerKind::kStrategy);
}

void SpecParser::ParseContexts(const json& doc, ExperimentSpec& spec) {
  // Contexts: each merged over context_defaults (an RFC 7386 merge patch).
  json defaults = json::object();
  if (auto it = doc.find("context_defaults"); it != doc.end()) {
    if (it->is_object()) defaults = *it;
    else Issue("/context_defaults", "an object merged under every context", DescribeJson(*it));
  }
  auto ctx_it = doc.find("contexts");
  if (ctx_it == doc.end() || !ctx_it->is_array() || ctx_it->empty()) {
    Issue("/contexts", "a non-empty array of terrain contexts", ctx_it == doc.end() ? "nothing" : DescribeJson(*ctx_it));
  } else {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < ctx_it->size(); ++i) {
      const std::string p = "/contexts/" + std::to_string(i);
      const json& raw = (*ctx_it)[i];
      if (!raw.is_object()) {
        Issue(p, "a context object", DescribeJson(raw));
        continue;
      }
      ContextSpec ctx;
      ctx.json = defaults;
      ctx.json.merge_patch(raw);
      CheckName(ctx.json, p, seen, ctx.name);
      JsonParamReader reader(&ctx.json, file_, p, &issues_);
      std::string ignored_name;
      reader.Visit({.name = "name", .description = "context name"}, ignored_name, {});
      const std::size_t before = issues_.size();
      ctx.terrain.VisitParams(reader);
      reader.ReportUnknownKeys();
      ctx.terrain.name = ctx.name;
      // Cross-field checks (grid size vs spacing, family parameters, patches),
      // each issue at the pointer of its field.
      if (issues_.size() == before) ctx.terrain.Validate(file_, p, &issues_);
      spec.contexts.push_back(std::move(ctx));
    }
  }
}

// Conditions: each merged over condition_defaults (an RFC 7386 merge patch).
// Once both layers configure, the Strategy is asked two things. Whether it
// can read the z of the condition's Interaction layer (a policy trained with
// another Interaction model cannot), with the z of an empty history. And
// the bounds it commands Θ within, which must lie inside the range every
// Execution accepts (core/layers/theta.h): one valid range per component.
// Any other problem of either layer is already an issue of its own.
void SpecParser::CheckStrategy(ConditionSpec& cond, const std::string& pointer) {
  if (robot_ == nullptr || cond.interaction.plugin.empty() || cond.strategy.plugin.empty()) return;
  const std::string at = cond.strategy.pointer.empty() ? pointer + "/strategy" : cond.strategy.pointer;
  std::string problem;
  try {
    const LayerPtr<InteractionLayer> interaction = BuildLayer<InteractionLayer>(registry_, cond.interaction, layer_config_);
    const LayerPtr<StrategyLayer> strategy = BuildLayer<StrategyLayer>(registry_, cond.strategy, layer_config_);
    problem = strategy->InteractionProblem(interaction->Infer(InteractionHistory{}));
    cond.theta_bounds = strategy->ThetaBounds();
  } catch (const std::exception&) {
    return;
  }
  if (!problem.empty()) Issue(at, "a Strategy that can read the z of " + pointer + "/interaction", problem);
  for (const ThetaBound& b : cond.theta_bounds) {
    const ThetaComponent* c = FindThetaComponent(b.name);
    if (c == nullptr)
      Issue(at, "a Strategy that commands components of Θ", "bounds for '" + b.name + "', not a component of Θ");
    else if (!(b.lower >= c->min && b.upper <= c->max && b.lower <= b.upper))
      Issue(at,
            "a Strategy whose " + b.name + " stays inside the range every Execution accepts [" + FormatReal(c->min) +
                ", " + FormatReal(c->max) + "] " + std::string(c->unit),
            "bounds [" + FormatReal(b.lower) + ", " + FormatReal(b.upper) + "]");
  }
}

void SpecParser::ParseConditions(const json& doc, ExperimentSpec& spec) {
  auto cond_it = doc.find("conditions");
  if (kind_ == SpecKind::kTraining) {
    if (cond_it != doc.end()) Issue("/conditions", "no conditions in a training spec (β is drawn per episode)", "an array");
    if (doc.contains("condition_defaults")) Issue("/condition_defaults", "no condition defaults in a training spec", "an object");
    spec.training_layers.name = "training";
    ParseLayerChoices(doc, "", spec.training_layers);
    spec.training_layers.execution = spec.execution;
    CheckStrategy(spec.training_layers, "");
    return;
  }
  json defaults = json::object();
  if (auto it = doc.find("condition_defaults"); it != doc.end()) {
    if (it->is_object()) defaults = *it;
    else Issue("/condition_defaults", "an object merged under every condition", DescribeJson(*it));
  }
  if (cond_it == doc.end() || !cond_it->is_array() || cond_it->empty()) {
    Issue("/conditions", "a non-empty array of conditions", cond_it == doc.end() ? "nothing" : DescribeJson(*cond_it));
  } else {
    std::set<std::string> seen;
    std::map<Role, std::string> by_role;  // one condition per role
    for (std::size_t i = 0; i < cond_it->size(); ++i) {
      const std::string p = "/conditions/" + std::to_string(i);
      const json& raw = (*cond_it)[i];
      if (!raw.is_object()) {
        Issue(p, "a condition object", DescribeJson(raw));
        continue;
      }
      ConditionSpec cond;
      cond.json = defaults;
      cond.json.merge_patch(raw);
      const json& merged = cond.json;
      CheckName(merged, p, seen, cond.name);
      JsonParamReader reader(&merged, file_, p, &issues_);
      std::string ignored_name;
      reader.Visit({.name = "name", .description = "condition name"}, ignored_name, {});
      reader.VisitSimplex3({.name = "preference", .unit = "1", .description = "physical preference eta"},
                           cond.preference);
      std::string role;
      reader.Visit({.name = "role",
                    .description = "what the condition stands for: the Fixed baseline, Balanced, or an objective's "
                                   "anchor (reports find conditions by role)"},
                   role, RoleNames());
      cond.role = ParseRole(role).value_or(Role::kNone);
      std::string seed_as;
      reader.Visit({.name = "seed_as",
                    .description = "draw the episode seeds as the named condition does (a counterfactual of it with "
                                   "one layer swapped sees the same per-episode randomness); default: its own name"},
                   seed_as, {});
      if (!seed_as.empty() && !std::regex_match(seed_as, kNamePattern))
        Issue(p + "/seed_as", "a condition name of letters, digits, '_', '-' or '.'", "'" + seed_as + "'");
      cond.seed_name = seed_as.empty() ? cond.name : seed_as;
      if (cond.role != Role::kNone) {
        const auto [other, fresh] = by_role.emplace(cond.role, cond.name);
        if (!fresh)
          Issue(p + "/role", "a role no other condition has", "'" + role + "', the role of condition '" + other->second + "' too");
      }
      for (const char* k : {"objective", "interaction", "strategy", "execution"}) reader.MarkKnown(k);
      reader.ReportUnknownKeys();
      ParseLayerChoices(merged, p, cond);
      cond.execution = merged.contains("execution")
                           ? ParsePluginChoice(&merged["execution"], p + "/execution", LayerKind::kExecution)
                           : spec.execution;
      CheckStrategy(cond, p);
      spec.conditions.push_back(std::move(cond));
    }
  }
}

bool IsUtf8(const std::string& s) {
  try {
    (void)json(s).dump();
    return true;
  } catch (const json::type_error&) {
    return false;
  }
}

}  // namespace

void ApplyOverrides(json& doc, const std::vector<std::string>& overrides, const std::string& file,
                    std::vector<ValidationIssue>* issues) {
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      issues->push_back({file, "--set " + o, "an override PATH=VALUE (e.g. task.timeout_s=20)", "'" + o + "'", {}});
      continue;
    }
    const std::string path = o.substr(0, eq);
    const std::string text = o.substr(eq + 1);
    // A key or string that is not UTF-8 would make every later dump() of the
    // document throw json::type_error (found by tests/fuzz/fuzz_spec_parser.cc).
    if (!IsUtf8(o)) {
      const std::string shown = json(o).dump(-1, ' ', false, json::error_handler_t::replace);  // quoted
      issues->push_back({file, "--set " + shown.substr(1, shown.size() - 2), "an override in UTF-8 text",
                         "bytes that are not UTF-8", {}});
      continue;
    }
    json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) value = text;  // not JSON: a plain string

    std::vector<std::string> tokens;
    std::stringstream ss(path);
    std::string t;
    while (std::getline(ss, t, '.')) tokens.push_back(t);
    json* node = &doc;
    std::string pointer;
    bool ok = true;
    for (std::size_t i = 0; i < tokens.size() && ok; ++i) {
      const std::string& tok = tokens[i];
      const bool last = i + 1 == tokens.size();
      if (tok.empty()) {
        issues->push_back({file, "--set " + path, "a dotted path with no empty parts", "'" + path + "'", {}});
        ok = false;
        break;
      }
      if (node->is_array()) {
        // At most 9 digits: std::stoul throws out_of_range beyond 2^64, and
        // no spec has 10^9 items.
        const bool numeric = tok.find_first_not_of("0123456789") == std::string::npos && tok.size() <= 9;
        if (!numeric || std::stoul(tok) >= node->size()) {
          issues->push_back({file, pointer + "/" + tok,
                             "an index below " + std::to_string(node->size()) + " (--set " + path + ")",
                             "'" + tok + "'", {}});
          ok = false;
          break;
        }
        node = &(*node)[std::stoul(tok)];
      } else if (node->is_object() || node->is_null()) {
        if (node->is_null()) *node = json::object();
        if (!last && !node->contains(tok)) (*node)[tok] = json::object();
        node = &(*node)[tok];
      } else {
        issues->push_back({file, pointer, "an object or array to descend into (--set " + path + ")",
                           DescribeJson(*node), {}});
        ok = false;
        break;
      }
      pointer += "/" + EscapePointerToken(tok);
    }
    if (ok) *node = value;
  }
}

ExperimentSpec LoadSpec(const fs::path& file, const std::vector<std::string>& overrides, PluginRegistry& registry,
                        SpecKind kind) {
  if (const std::string problem = InputFileProblem(file); !problem.empty())
    throw InputError(file.string() + ": expected a spec file (JSON, a regular file of at most " +
                     std::to_string(kMaxInputFileBytes >> 20) + " MiB), found " + problem);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read spec file");
  std::stringstream buf;
  buf << in.rdbuf();
  return LoadSpecText(buf.str(), file, overrides, registry, kind);
}

ExperimentSpec LoadSpecText(const std::string& text, const fs::path& file, const std::vector<std::string>& overrides,
                            PluginRegistry& registry, SpecKind kind) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON at " + LineColumn(text, e.byte ? e.byte - 1 : 0) + ": " +
                     e.what());
  } catch (const json::exception& e) {
    // E.g. out_of_range 406 for 1e999 (found by tests/fuzz/fuzz_spec_parser.cc):
    // not a parse_error, and it escaped as an "internal error".
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }

  ExperimentSpec spec;
  spec.file = file.string();
  spec.dir = file.parent_path();
  spec.overrides = overrides;
  std::vector<ValidationIssue> issues;
  ApplyOverrides(doc, overrides, spec.file, &issues);
  // Generated contexts become written ones before the hash: the stored spec
  // holds them, and a spec writing them out is the same experiment.
  spec.generated = ExpandContextGenerators(doc, spec.file, &issues);
  spec.effective = doc;
  spec.canonical_json = doc.dump();
  spec.hash = Sha256Hex(spec.canonical_json);

  registry.DiscoverAll();  // broken files elsewhere are reported by `tracer plugins`
  SpecParser parser(spec.file, spec.dir, registry, kind);
  parser.Parse(doc, spec);
  for (auto& i : parser.issues()) issues.push_back(std::move(i));
  if (!issues.empty()) throw ValidationError(std::move(issues));
  spec.input_files = std::move(parser.input_files_);
  spec.plugin_sha256 = std::move(parser.plugin_sha256_);
  spec.identity_hash = IdentityHash(spec);
  return spec;
}

std::string IdentityHash(const ExperimentSpec& spec) {
  std::string text = spec.canonical_json;
  for (const InputFile& f : spec.input_files) text += "\nfile " + f.pointer + " " + f.sha256;
  for (const auto& [name, sha] : spec.plugin_sha256) text += "\nplugin " + name + " " + sha;
  return Sha256Hex(text);
}

SpecKind DetectSpecKind(const fs::path& file) {
  if (!InputFileProblem(file).empty()) return SpecKind::kExperiment;  // LoadSpec then reports it
  std::ifstream in(file);
  const json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
  return doc.is_object() && doc.contains("training") ? SpecKind::kTraining : SpecKind::kExperiment;
}

ContextSummary Summarize(TerrainContext& context) {
  ParamLister lister;
  context.VisitParams(lister);
  ContextSummary s;
  for (const ParamEntry& e : lister.entries()) {
    const json v = json::parse(e.value);
    if (e.path == "terrain/type" && v.is_string()) s.terrain_type = v.get<std::string>();
    if (e.path == "terrain/seed" && v.is_number()) s.terrain_seed = v.get<std::int64_t>();
    if (e.path == "friction" && v.is_number()) s.friction = v.get<double>();
    if (e.path == "payload_kg" && v.is_number()) s.payload_kg = v.get<double>();
  }
  return s;
}

}  // namespace tracer
