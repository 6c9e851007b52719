#include "core/common/range_checker.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/param_list.h"

namespace tracer {

namespace {
std::string Quoted(const std::string& s) { return "\"" + s + "\""; }
}  // namespace

void RangeChecker::Visit(const ParamSpec& s, double& v) {
  if (std::isnan(v) && in_array_ > 0 && !s.required) return;
  if (std::isnan(v) && s.required) return sink_->Add(Pointer(s.name), "required key '" + s.name + "'", "nothing");
  if (!(v >= s.min && v <= s.max)) sink_->Add(Pointer(s.name), RangeText(s), FormatReal(v));
}

void RangeChecker::Visit(const ParamSpec& s, std::int64_t& v) {
  const double d = static_cast<double>(v);
  if (!(d >= s.min && d <= s.max)) sink_->Add(Pointer(s.name), RangeText(s), std::to_string(v));
}

void RangeChecker::Visit(const ParamSpec& s, std::string& v, const std::vector<std::string>& choices) {
  if (choices.empty() || std::find(choices.begin(), choices.end(), v) != choices.end()) return;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + Quoted(c);
  sink_->Add(Pointer(s.name), "one of " + list, Quoted(v));
}

void RangeChecker::Visit(const ParamSpec& s, std::vector<double>& v, std::size_t length) {
  if (v.size() != length) sink_->Add(Pointer(s.name), std::to_string(length) + " numbers", std::to_string(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] >= s.min && v[i] <= s.max))
      sink_->Add(Pointer(s.name) + "/" + std::to_string(i), RangeText(s), FormatReal(v[i]));
}

void RangeChecker::Visit(const ParamSpec& s, std::optional<double>& v) {
  if (v && !(*v >= s.min && *v <= s.max)) sink_->Add(Pointer(s.name), RangeText(s), FormatReal(*v));
}

void RangeChecker::VisitObjectArray(const ParamSpec& s, ParamObjectArray& items) {
  const double n = static_cast<double>(items.size());
  if (!(n >= s.min && n <= s.max)) {
    std::ostringstream os;
    os << "at most " << FormatReal(s.max) << " elements";
    sink_->Add(Pointer(s.name), os.str(), std::to_string(items.size()));
  }
  ++in_array_;
  for (std::size_t i = 0; i < items.size(); ++i) {
    prefix_.push_back(s.name);
    prefix_.push_back(std::to_string(i));
    items.VisitElement(i, *this);
    prefix_.pop_back();
    prefix_.pop_back();
  }
  --in_array_;
}

std::string RangeChecker::Pointer(const std::string& key) const {
  std::string p;
  for (const auto& g : prefix_) p += "/" + g;
  return p + "/" + key;
}

std::string RangeChecker::RangeText(const ParamSpec& s) {
  std::ostringstream os;
  os << "a value in [" << FormatReal(s.min) << ", " << FormatReal(s.max) << "]";
  if (!s.unit.empty() && s.unit != "1") os << " " << s.unit;
  return os.str();
}

}  // namespace tracer
