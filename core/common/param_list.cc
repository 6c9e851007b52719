#include "core/common/param_list.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace tracer {

std::string SimplexViolation(const std::array<double, 3>& w) {
  double sum = 0.0;
  for (double v : w) {
    if (!std::isfinite(v)) return "a non-finite weight";
    if (v < -kSimplexTolerance) {
      std::ostringstream os;
      os << "a negative weight " << v;
      return os.str();
    }
    sum += v;
  }
  if (std::abs(sum - 1.0) > kSimplexTolerance) {
    std::ostringstream os;
    os.precision(10);
    os << "weights summing to " << sum;
    return os.str();
  }
  return {};
}

namespace {

std::string JsonString(const std::string& s) {
  std::string out("\"");
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

/// Writes the visited values as compact JSON text, nested like the JSON a
/// reader accepts: groups become objects, object arrays arrays.
class JsonTextWriter final : public ParamVisitor {
 public:
  JsonTextWriter() { Open('{'); }
  std::string Finish() {
    Close('}');
    return std::move(text_);
  }

  void Visit(const ParamSpec& s, double& v) override { Key(s.name).append(FormatReal(v)); }
  void Visit(const ParamSpec& s, std::int64_t& v) override { Key(s.name).append(std::to_string(v)); }
  void Visit(const ParamSpec& s, bool& v) override { Key(s.name).append(v ? "true" : "false"); }
  void Visit(const ParamSpec& s, std::string& v, const std::vector<std::string>&) override {
    Key(s.name).append(JsonString(v));
  }
  void Visit(const ParamSpec& s, std::vector<double>& v, std::size_t) override {
    std::string& t = Key(s.name).append("[");
    for (std::size_t i = 0; i < v.size(); ++i) t.append(i ? "," : "").append(FormatReal(v[i]));
    t.append("]");
  }
  void VisitSimplex3(const ParamSpec& s, std::array<double, 3>& v) override {
    std::string& t = Key(s.name).append("[");
    for (std::size_t i = 0; i < 3; ++i) t.append(i ? "," : "").append(FormatReal(v[i]));
    t.append("]");
  }
  void BeginGroup(const std::string& name, const std::string&) override {
    Key(name);
    Open('{');
  }
  void EndGroup() override { Close('}'); }
  void VisitObjectArray(const ParamSpec& s, ParamObjectArray& items) override {
    Key(s.name);
    text_ += ArrayText(items);
  }
  void Visit(const ParamSpec& s, std::optional<double>& v) override { Key(s.name).append(v ? FormatReal(*v) : "null"); }

  static std::string ArrayText(ParamObjectArray& items) {
    std::string t("[");
    for (std::size_t i = 0; i < items.size(); ++i) {
      JsonTextWriter w;
      items.VisitElement(i, w);
      t.append(i ? "," : "").append(w.Finish());
    }
    return t.append("]");
  }

 private:
  std::string& Key(const std::string& name) {
    if (!first_.back()) text_ += ',';
    first_.back() = false;
    return text_.append(JsonString(name)).append(":");
  }
  void Open(char c) {
    text_ += c;
    first_.push_back(true);
  }
  void Close(char c) {
    text_ += c;
    first_.pop_back();
  }
  std::string text_;
  std::vector<bool> first_;
};

}  // namespace

std::string FormatReal(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

ParamEntry& ParamLister::Add(const ParamSpec& spec, const std::string& type, std::string value) {
  ParamEntry e;
  for (const auto& p : prefix_) e.path += p + "/";
  e.path += spec.name;
  e.type = type;
  e.unit = spec.unit;
  e.description = spec.description;
  e.value = std::move(value);
  e.has_range = std::isfinite(spec.min) || std::isfinite(spec.max);
  e.min = spec.min;
  e.max = spec.max;
  entries_.push_back(std::move(e));
  return entries_.back();
}

void ParamLister::Visit(const ParamSpec& spec, double& value) { Add(spec, "real", FormatReal(value)); }
void ParamLister::Visit(const ParamSpec& spec, std::optional<double>& value) {
  Add(spec, "real?", value ? FormatReal(*value) : "null");
}
void ParamLister::Visit(const ParamSpec& spec, std::int64_t& value) {
  Add(spec, "integer", std::to_string(value));
}
void ParamLister::Visit(const ParamSpec& spec, bool& value) { Add(spec, "boolean", value ? "true" : "false"); }
void ParamLister::Visit(const ParamSpec& spec, std::string& value, const std::vector<std::string>& choices) {
  Add(spec, "string", "\"" + value + "\"").choices = choices;
}
void ParamLister::Visit(const ParamSpec& spec, std::vector<double>& value, std::size_t length) {
  std::string text("[");
  for (std::size_t i = 0; i < value.size(); ++i) text.append(i ? ", " : "").append(FormatReal(value[i]));
  Add(spec, "real[" + std::to_string(length) + "]", text.append("]"));
}
void ParamLister::VisitSimplex3(const ParamSpec& spec, std::array<double, 3>& value) {
  // Built by append: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
  std::string text("[");
  for (std::size_t i = 0; i < 3; ++i) text.append(i ? ", " : "").append(FormatReal(value[i]));
  Add(spec, "simplex3", text.append("]"));
}
void ParamLister::BeginGroup(const std::string& name, const std::string&) { prefix_.push_back(name); }
void ParamLister::EndGroup() {
  if (!prefix_.empty()) prefix_.pop_back();
}
void ParamLister::VisitObjectArray(const ParamSpec& spec, ParamObjectArray& items) {
  ParamLister element;
  items.VisitPrototype(element);
  Add(spec, "object[]", JsonTextWriter::ArrayText(items)).fields = element.entries_;
}

nlohmann::json ParamEntriesJson(const std::vector<ParamEntry>& entries) {
  nlohmann::json params = nlohmann::json::array();
  for (const ParamEntry& e : entries) {
    nlohmann::json p = {{"name", e.path}, {"type", e.type}, {"unit", e.unit}, {"description", e.description},
                        {"default", nlohmann::json::parse(e.value)}};
    if (e.has_range) p["range"] = {FormatReal(e.min), FormatReal(e.max)};
    if (!e.choices.empty()) p["choices"] = e.choices;
    if (!e.fields.empty()) p["fields"] = ParamEntriesJson(e.fields);
    params.push_back(p);
  }
  return params;
}

namespace {
std::string PadRight(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}
}  // namespace

std::string FormatParamEntries(const nlohmann::json& params, const std::string& indent) {
  std::string out;
  for (const auto& q : params) {
    std::string range;
    if (q.contains("range"))
      range = " in [" + q["range"][0].get<std::string>() + ", " + q["range"][1].get<std::string>() + "]";
    if (q.contains("choices")) {
      range += " one of";
      for (const auto& c : q["choices"]) range += " " + c.get<std::string>();
    }
    out += indent + PadRight(q["name"].get<std::string>(), 22) + " " + PadRight(q["type"].get<std::string>(), 9) +
           " [" + q["unit"].get<std::string>() + "] default " + q["default"].dump() + range + "  " +
           q["description"].get<std::string>() + "\n";
    if (q.contains("fields")) out += FormatParamEntries(q["fields"], indent + "    ");
  }
  return out;
}

namespace {
// A table cell: bars escaped so that a description cannot split the row.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

void AppendParamRows(const nlohmann::json& params, const std::string& prefix, std::string& out) {
  for (const auto& q : params) {
    std::string range;
    if (q.contains("range")) range = "[" + q["range"][0].get<std::string>() + ", " + q["range"][1].get<std::string>() + "]";
    if (q.contains("choices")) {
      for (const auto& c : q["choices"]) range += (range.empty() ? "`" : " \\| `") + c.get<std::string>() + "`";
    }
    const std::string name = prefix + q["name"].get<std::string>();
    out += "| `" + name + "` | " + q["type"].get<std::string>() + " | " + Cell(q["unit"].get<std::string>()) +
           " | " + Cell(q["default"].dump()) + " | " + range + " | " + Cell(q["description"].get<std::string>()) +
           " |\n";
    if (q.contains("fields")) AppendParamRows(q["fields"], name + "[]/", out);
  }
}
}  // namespace

std::string ParamTableMarkdown(const nlohmann::json& params) {
  std::string out = "| param | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
  AppendParamRows(params, "", out);
  return out;
}

}  // namespace tracer
