#include "core/common/json_params.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/input_file.h"
#include "core/common/param_list.h"

namespace tracer {

using nlohmann::json;

std::string DescribeJson(const json& v) {
  std::string text = v.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "boolean " + text;
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "integer " + text;
    case json::value_t::number_float: return "number " + text;
    case json::value_t::string: return "string " + text;
    case json::value_t::array: return "array " + text;
    case json::value_t::object: return "object " + text;
    default: return text;
  }
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string DidYouMean(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 2) + 1;
  for (const auto& c : candidates) {
    std::size_t d = EditDistance(key, c);
    // A key missing its unit suffix ("kp" for "kp_Nmprad") is a near miss too.
    if (key.size() >= 2 && c.rfind(key, 0) == 0) d = std::min<std::size_t>(d, 1);
    // ...and so is a typo in the part before the suffix ("v_maxx" for "v_max_mps").
    if (key.size() >= 4 && c.size() > key.size()) d = std::min(d, EditDistance(key, c.substr(0, key.size())) + 1);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best.empty() ? std::string() : "did you mean '" + best + "'?";
}

std::string EscapePointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

JsonParamReader::JsonParamReader(const json* object, std::string file, std::string pointer,
                                 std::vector<ValidationIssue>* issues)
    : file_(std::move(file)), issues_(issues) {
  const bool ok = object != nullptr && object->is_object();
  if (object != nullptr && !object->is_null() && !object->is_object())
    Issue(pointer, "an object", DescribeJson(*object));
  stack_.push_back(Frame{ok ? object : nullptr, std::move(pointer), {}, ok});
}

std::string JsonParamReader::PointerOf(const std::string& key) const {
  return stack_.back().pointer + "/" + EscapePointerToken(key);
}

void JsonParamReader::Issue(const std::string& pointer, std::string expected, std::string found, std::string hint) {
  issues_->push_back(ValidationIssue{file_, pointer, std::move(expected), std::move(found), std::move(hint)});
}

const json* JsonParamReader::Find(const ParamSpec& spec) {
  Frame& f = stack_.back();
  f.consumed.insert(spec.name);
  if (f.object != nullptr) {
    auto it = f.object->find(spec.name);
    if (it != f.object->end()) return &*it;
  }
  if (spec.required) Issue(PointerOf(spec.name), "required key '" + spec.name + "'", "nothing");
  return nullptr;
}

bool JsonParamReader::CheckRange(const ParamSpec& spec, double v, const std::string& pointer) {
  const bool ok = v >= spec.min && v <= spec.max;
  if (!ok) {
    std::ostringstream os;
    os << "a value in [" << FormatReal(spec.min) << ", " << FormatReal(spec.max) << "]";
    if (!spec.unit.empty() && spec.unit != "1") os << " " << spec.unit;
    Issue(pointer, os.str(), FormatReal(v));
  }
  return ok;
}

void JsonParamReader::Visit(const ParamSpec& spec, double& value) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  if (j->is_null() && stack_.back().array_element && !spec.required) return;
  const std::string p = PointerOf(spec.name);
  if (!j->is_number()) return Issue(p, "a number", DescribeJson(*j));
  const double v = j->get<double>();
  if (CheckRange(spec, v, p)) value = v;
}

void JsonParamReader::Visit(const ParamSpec& spec, std::optional<double>& value) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  if (j->is_null()) {
    value.reset();
    return;
  }
  const std::string p = PointerOf(spec.name);
  if (!j->is_number()) return Issue(p, "a number or null (not set)", DescribeJson(*j));
  const double v = j->get<double>();
  if (CheckRange(spec, v, p)) value = v;
}

void JsonParamReader::Visit(const ParamSpec& spec, std::int64_t& value) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  const std::string p = PointerOf(spec.name);
  std::int64_t parsed = 0;
  if (j->is_number_float() && std::floor(j->get<double>()) == j->get<double>() &&
      std::abs(j->get<double>()) < 9.0e15) {
    parsed = static_cast<std::int64_t>(j->get<double>());
  } else if (j->is_number_unsigned()) {
    if (j->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
      return Issue(p, "an integer below 2^63", DescribeJson(*j));
    parsed = static_cast<std::int64_t>(j->get<std::uint64_t>());
  } else if (j->is_number_integer()) {
    parsed = j->get<std::int64_t>();
  } else {
    return Issue(p, "an integer", DescribeJson(*j));
  }
  if (!CheckRange(spec, static_cast<double>(parsed), p)) return;
  value = parsed;
}

void JsonParamReader::Visit(const ParamSpec& spec, bool& value) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  if (!j->is_boolean()) return Issue(PointerOf(spec.name), "a boolean", DescribeJson(*j));
  value = j->get<bool>();
}

void JsonParamReader::Visit(const ParamSpec& spec, std::string& value, const std::vector<std::string>& choices) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  const std::string p = PointerOf(spec.name);
  if (!j->is_string()) return Issue(p, "a string", DescribeJson(*j));
  const std::string v = j->get<std::string>();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : " | ") + ("\"" + c + "\"");
    return Issue(p, "one of " + list, DescribeJson(*j), DidYouMean(v, choices));
  }
  if (spec.file && !v.empty()) {
    const std::filesystem::path path = std::filesystem::path(v).is_absolute() ? std::filesystem::path(v) : file_dir_ / v;
    if (const std::string problem = InputFileProblem(path); !problem.empty())
      return Issue(p, "a regular file of at most " + std::to_string(kMaxInputFileBytes >> 20) + " MiB",
                   "'" + v + "' (" + path.string() + "): " + problem);
    files_.push_back({p, path});
  }
  value = v;
}

void JsonParamReader::Visit(const ParamSpec& spec, std::vector<double>& value, std::size_t length) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  const std::string p = PointerOf(spec.name);
  if (!j->is_array() || j->size() != length)
    return Issue(p, "an array of " + std::to_string(length) + " numbers", DescribeJson(*j));
  std::vector<double> v;
  bool ok = true;
  for (std::size_t i = 0; i < length; ++i) {
    const json& e = (*j)[i];
    const std::string pi = p + "/" + std::to_string(i);
    if (!e.is_number()) {
      Issue(pi, "a number", DescribeJson(e));
      ok = false;
      continue;
    }
    if (!CheckRange(spec, e.get<double>(), pi)) ok = false;
    v.push_back(e.get<double>());
  }
  if (ok) value = v;
}

void JsonParamReader::VisitSimplex3(const ParamSpec& spec, std::array<double, 3>& value) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  const std::string p = PointerOf(spec.name);
  if (!j->is_array() || j->size() != 3 || !(*j)[0].is_number() || !(*j)[1].is_number() || !(*j)[2].is_number())
    return Issue(p, "an array of 3 numbers [motion, stability, energy]", DescribeJson(*j));
  const std::array<double, 3> v{(*j)[0].get<double>(), (*j)[1].get<double>(), (*j)[2].get<double>()};
  const std::string why = SimplexViolation(v);
  if (!why.empty()) return Issue(p, "three non-negative weights summing to 1 (the simplex)", DescribeJson(*j) + ", " + why);
  value = v;
}

void JsonParamReader::BeginGroup(const std::string& name, const std::string&) {
  Frame& parent = stack_.back();
  parent.consumed.insert(name);
  const std::string p = PointerOf(name);
  const json* child = nullptr;
  if (parent.object != nullptr) {
    auto it = parent.object->find(name);
    if (it != parent.object->end()) {
      if (it->is_object()) child = &*it;
      else Issue(p, "an object", DescribeJson(*it));
    }
  }
  stack_.push_back(Frame{child, p, {}, child != nullptr});
}

void JsonParamReader::EndGroup() {
  if (stack_.size() <= 1) return;
  finished_.push_back(std::move(stack_.back()));
  stack_.pop_back();
}

void JsonParamReader::VisitObjectArray(const ParamSpec& spec, ParamObjectArray& items) {
  const json* j = Find(spec);
  if (j == nullptr) return;
  const std::string p = PointerOf(spec.name);
  if (!j->is_array()) return Issue(p, "an array of objects", DescribeJson(*j));
  const double n = static_cast<double>(j->size());
  if (!(n >= spec.min && n <= spec.max)) {
    std::ostringstream os;
    os << "an array of " << FormatReal(std::max(0.0, spec.min));
    if (std::isfinite(spec.max)) os << " to " << FormatReal(spec.max);
    else os << " or more";
    os << " objects";
    return Issue(p, os.str(), "an array of " + std::to_string(j->size()));
  }
  items.Reset(j->size());
  for (std::size_t i = 0; i < j->size(); ++i) {
    const json& e = (*j)[i];
    const std::string pi = p + "/" + std::to_string(i);
    if (!e.is_object()) {
      Issue(pi, "an object", DescribeJson(e));
      continue;
    }
    stack_.push_back(Frame{&e, pi, {}, true, true});
    items.VisitElement(i, *this);
    finished_.push_back(std::move(stack_.back()));
    stack_.pop_back();
  }
}

void JsonParamReader::ReportUnknown(const Frame& f) {
  if (f.object == nullptr) return;
  std::vector<std::string> known(f.consumed.begin(), f.consumed.end());
  for (const auto& [key, val] : f.object->items()) {
    if (f.consumed.count(key) != 0) continue;
    std::string expected = known.empty() ? "no keys here" : "one of the known keys";
    if (!known.empty() && known.size() <= 12) {
      expected = "one of ";
      for (std::size_t i = 0; i < known.size(); ++i) expected += (i ? ", " : "") + ("'" + known[i] + "'");
    }
    Issue(f.pointer + "/" + EscapePointerToken(key), expected, "unknown key '" + key + "'", DidYouMean(key, known));
  }
}

void JsonParamReader::ReportUnknownKeys() {
  for (const Frame& f : finished_) ReportUnknown(f);
  for (const Frame& f : stack_) ReportUnknown(f);
  finished_.clear();
}

}  // namespace tracer
