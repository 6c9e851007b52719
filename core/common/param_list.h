#pragma once
// A ParamVisitor that reads every parameter into a flat list (for
// `tracer plugins`, docs and the SQLite `param` rows).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/param.h"

namespace tracer {

struct ParamEntry {
  std::string path;        ///< slash-joined, e.g. "terrain/seed"
  std::string type;        ///< "real", "real?" (optional), "integer", "boolean", "string", "real[N]", "simplex3", "object[]"
  std::string unit;
  std::string description;
  std::string value;       ///< current value as JSON text (the default before parsing)
  double min = 0.0, max = 0.0;  ///< for "object[]": bounds on the number of elements
  bool has_range = false;
  std::vector<std::string> choices;
  /// For "object[]": the element's parameters as a new (default) element
  /// has them, paths relative to the element. `value` holds the whole array.
  std::vector<ParamEntry> fields;
};

class ParamLister final : public ParamVisitor {
 public:
  void Visit(const ParamSpec& spec, double& value) override;
  void Visit(const ParamSpec& spec, std::int64_t& value) override;
  void Visit(const ParamSpec& spec, bool& value) override;
  void Visit(const ParamSpec& spec, std::string& value, const std::vector<std::string>& choices) override;
  void Visit(const ParamSpec& spec, std::vector<double>& value, std::size_t length) override;
  void VisitSimplex3(const ParamSpec& spec, std::array<double, 3>& value) override;
  void BeginGroup(const std::string& name, const std::string& description) override;
  void EndGroup() override;
  /// One entry for the whole array: value = the array as JSON text, fields =
  /// the element schema. Elements get no entries of their own.
  void VisitObjectArray(const ParamSpec& spec, ParamObjectArray& items) override;
  /// type "real?"; value "null" when not set.
  void Visit(const ParamSpec& spec, std::optional<double>& value) override;

  const std::vector<ParamEntry>& entries() const { return entries_; }

 private:
  ParamEntry& Add(const ParamSpec& spec, const std::string& type, std::string value);
  std::vector<std::string> prefix_;
  std::vector<ParamEntry> entries_;
};

/// Shortest round-trip text of a double, as JSON (non-finite -> "null").
std::string FormatReal(double v);

/// The entries as `tracer plugins --json` lists them: name, type, unit,
/// description, default, and range, choices and (object arrays) fields when
/// present.
nlohmann::json ParamEntriesJson(const std::vector<ParamEntry>& entries);

/// ParamEntriesJson's list as `tracer plugins` prints it, one line per
/// entry ("name type [unit] default D in [lo, hi]  description"), fields of
/// object arrays indented below their array.
std::string FormatParamEntries(const nlohmann::json& params, const std::string& indent);

/// ParamEntriesJson's list as the Markdown table of a plugin's README
/// (`tracer plugins --markdown`): | param | type | unit | default | range |
/// meaning |, fields of object arrays as `array[]/field` rows. The READMEs
/// hold this exact text, which a test compares with the plugin's own list.
std::string ParamTableMarkdown(const nlohmann::json& params);


}  // namespace tracer
