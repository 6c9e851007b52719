#include "analysis/compare/join.h"

#include <cmath>
#include <set>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/common/error.h"

namespace tracer::analysis {

namespace {

// A context's stored spec without its name: what makes two contexts the same.
nlohmann::json Content(const Study& s, const std::string& context) {
  const auto it = s.context_json.find(context);
  nlohmann::json j = it == s.context_json.end() ? nlohmann::json::object() : nlohmann::json::parse(it->second);
  if (j.is_object()) j.erase("name");
  return j;
}

// Copies `from`'s per-condition records of one context into `to` under the
// joined names.
void CopyContext(const Study& from, const std::string& from_context, const std::string& prefix,
                 const std::string& to_context, Study& to) {
  if (const auto cells = from.cells.find(from_context); cells != from.cells.end())
    for (const auto& [condition, cell] : cells->second) to.cells[to_context][prefix + condition] = cell;
  for (const auto& [condition, by_episode] : from.reached)
    for (const auto& [key, reached] : by_episode)
      if (key.first == from_context) to.reached[prefix + condition][{to_context, key.second}] = reached;
}

void CopyConditions(const Study& from, const std::string& prefix, Study& to) {
  for (const std::string& k : from.conditions) {
    to.conditions.push_back(prefix + k);
    if (const auto r = from.role_of.find(k); r != from.role_of.end()) to.role_of[prefix + k] = r->second;
    if (const auto e = from.eta.find(k); e != from.eta.end()) to.eta[prefix + k] = e->second;
    if (const auto b = from.theta_bounds.find(k); b != from.theta_bounds.end()) to.theta_bounds[prefix + k] = b->second;
  }
}

}  // namespace

JoinedStudy JoinStudies(const Study& first, const Study& second) {
  if (std::abs(first.dt_decision_s - second.dt_decision_s) > 1e-12)
    throw InputError(fmt::format("experiments '{}' and '{}' decide every {} s and {} s: their comparisons would not "
                                 "share a completion-time tie band",
                                 first.experiment.name, second.experiment.name, first.dt_decision_s,
                                 second.dt_decision_s));
  JoinedStudy j;
  j.second_prefix = (first.experiment.name == second.experiment.name ? std::string("second") : second.experiment.name) + "/";
  j.study.experiment = first.experiment;
  j.study.experiment.name = first.experiment.name + " + " + second.experiment.name;
  j.study.dt_decision_s = first.dt_decision_s;
  CopyConditions(first, "", j.study);
  CopyConditions(second, j.second_prefix, j.study);

  std::vector<nlohmann::json> second_content;
  for (const std::string& c : second.contexts) second_content.push_back(Content(second, c));
  std::set<std::size_t> used;
  for (const std::string& c : first.contexts) {
    const nlohmann::json mine = Content(first, c);
    // Of the unused content-equal contexts, the one with the same name, else
    // the first: contexts that only differ by name pair up in order.
    std::size_t match = second.contexts.size();
    for (std::size_t i = 0; i < second.contexts.size(); ++i) {
      if (used.count(i) || second_content[i] != mine) continue;
      if (second.contexts[i] == c) {
        match = i;
        break;
      }
      if (match == second.contexts.size()) match = i;
    }
    if (match == second.contexts.size()) {
      j.only_first.push_back(c);
      continue;
    }
    used.insert(match);
    j.matched.emplace_back(c, second.contexts[match]);
    j.study.contexts.push_back(c);
    j.study.context_json[c] = first.context_json.count(c) ? first.context_json.at(c) : "{}";
    CopyContext(first, c, "", c, j.study);
    CopyContext(second, second.contexts[match], j.second_prefix, c, j.study);
  }
  for (std::size_t i = 0; i < second.contexts.size(); ++i)
    if (!used.count(i)) j.only_second.push_back(second.contexts[i]);
  if (j.matched.empty())
    throw InputError(fmt::format("experiments '{}' and '{}' share no context by content (a context's stored spec, "
                                 "its name aside: terrain, ground, payload, perturbation)",
                                 first.experiment.name, second.experiment.name));
  return j;
}

}  // namespace tracer::analysis
