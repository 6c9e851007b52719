#include "analysis/diagnose/rule_thresholds.h"

#include <fmt/core.h>

#include <algorithm>
#include <map>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/json_file.h"

namespace tracer::analysis {

namespace {

const std::vector<std::string> kLayers = {"objective", "interaction", "strategy", "execution"};

int Changed(const DiagnosisThresholds& t) {
  const DiagnosisThresholds d;
  return (t.solver_failure_share != d.solver_failure_share) + (t.theta_shift != d.theta_shift) +
         (t.at_bound_share != d.at_bound_share) + (t.tracking_error_mps != d.tracking_error_mps) +
         (t.response_error != d.response_error);
}

double LowestShare(const RuleListScore& s) {
  double lowest = 1.0;
  for (const std::string& l : kLayers)
    if (s.TotalOf(l) > 0) lowest = std::min(lowest, static_cast<double>(s.CorrectOf(l)) / s.TotalOf(l));
  return lowest;
}

// Each labelled case with the rule list's evidence for it (null when the
// rule list keeps the case), found once for every threshold set scored.
using ResolvedCase = std::pair<const LabelledCase*, const DiagnosisEvidence*>;

std::vector<ResolvedCase> Resolve(const Diagnosis& evidence, const std::vector<LabelledCase>& cases) {
  std::map<std::pair<std::string, std::string>, const DiagnosisEvidence*> by_case;
  for (const DiagnosisEntry& e : evidence.entries) by_case[{e.objective, e.context}] = &e.evidence;
  std::vector<ResolvedCase> out;
  for (const LabelledCase& c : cases) {
    const auto it = by_case.find({c.condition, c.context});
    out.emplace_back(&c, it == by_case.end() ? nullptr : it->second);
  }
  return out;
}

RuleListScore Score(const std::vector<ResolvedCase>& cases, const DiagnosisThresholds& t) {
  RuleListScore s;
  s.thresholds = t;
  for (const auto& [c, e] : cases) {
    const std::string label = e ? AttributeRuleList(*e, t).first : "not listed";
    ++s.confusion[c->injected][label];
    ++s.total;
    s.correct += label == c->injected;
  }
  return s;
}

}  // namespace

int RuleListScore::CorrectOf(const std::string& layer) const {
  const auto it = confusion.find(layer);
  if (it == confusion.end()) return 0;
  const auto n = it->second.find(layer);
  return n == it->second.end() ? 0 : n->second;
}

int RuleListScore::TotalOf(const std::string& layer) const {
  const auto it = confusion.find(layer);
  int n = 0;
  if (it != confusion.end())
    for (const auto& [label, count] : it->second) n += count;
  return n;
}

std::vector<LabelledCase> ReadLabelledCases(const std::filesystem::path& file) {
  const nlohmann::json j =
      nlohmann::json::parse(json_io::ReadText(file, "the interventional diagnosis"), nullptr, false);
  if (!j.is_array())
    throw InputError(file.string() + ": expected the JSON list of `tracer diagnose --format json`, found " +
                     (j.is_discarded() ? std::string("no valid JSON") : std::string(j.type_name())));
  std::vector<LabelledCase> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& e = j[i];
    if (!e.is_object() || !e.value("condition", nlohmann::json()).is_string() ||
        !e.value("context", nlohmann::json()).is_string())
      throw InputError(fmt::format("{}: /{}: expected an entry with \"condition\" and \"context\", found {}",
                                   file.string(), i, e.dump().substr(0, 80)));
    if (e.value("injected_status", "") != "lost") continue;
    const std::string injected = e.value("injected", "");
    if (std::find(kLayers.begin(), kLayers.end(), injected) == kLayers.end())
      throw InputError(fmt::format("{}: /{}/injected: expected a layer, found '{}'", file.string(), i, injected));
    out.push_back({e["condition"].get<std::string>(), e["context"].get<std::string>(), injected});
  }
  if (out.empty())
    throw InputError(file.string() + ": expected entries of injected faults that lost a preference "
                     "(\"injected_status\": \"lost\": the diagnosis of a fault study), found none");
  return out;
}

RuleListScore ScoreRuleList(const Diagnosis& evidence, const std::vector<LabelledCase>& cases,
                            const DiagnosisThresholds& t) {
  return Score(Resolve(evidence, cases), t);
}

std::vector<RuleListScore> ChooseRuleThresholds(const Diagnosis& evidence, const std::vector<LabelledCase>& cases,
                                                const ThresholdGrid& g) {
  const std::vector<ResolvedCase> resolved = Resolve(evidence, cases);
  std::vector<RuleListScore> all;
  for (double a : g.solver_failure_share)
    for (double b : g.theta_shift)
      for (double c : g.at_bound_share)
        for (double d : g.tracking_error_mps)
          for (double e : g.response_error) all.push_back(Score(resolved, {a, b, c, d, e}));
  std::stable_sort(all.begin(), all.end(), [](const RuleListScore& x, const RuleListScore& y) {
    if (x.correct != y.correct) return x.correct > y.correct;
    if (LowestShare(x) != LowestShare(y)) return LowestShare(x) > LowestShare(y);
    return Changed(x.thresholds) < Changed(y.thresholds);
  });
  return all;
}

std::string RenderRuleListScore(const RuleListScore& s, const std::string& title) {
  const DiagnosisThresholds& t = s.thresholds;
  std::string o = fmt::format(
      "{}: NMPC failures > {:g} of solves, Θ shift < {:g}, at a bound on > {:g} of decisions, tracking error > {:g} "
      "m/s, response error > {:g}: {} of {} correct\n\n",
      title, t.solver_failure_share, t.theta_shift, t.at_bound_share, t.tracking_error_mps, t.response_error,
      s.correct, s.total);
  const std::vector<std::string> columns = {"objective", "interaction", "strategy", "execution", "not listed"};
  o += "| injected \\ rule list |";
  for (const std::string& c : columns) o += " " + c + " |";
  o += " correct |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& l : kLayers) {
    o += "| " + l + " |";
    for (const std::string& c : columns) {
      const auto row = s.confusion.find(l);
      const int n = row == s.confusion.end() || !row->second.count(c) ? 0 : row->second.at(c);
      o += fmt::format(" {} |", n);
    }
    o += s.TotalOf(l) > 0 ? fmt::format(" {}/{} |\n", s.CorrectOf(l), s.TotalOf(l)) : " — |\n";
  }
  return o;
}

}  // namespace tracer::analysis
