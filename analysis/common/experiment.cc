#include "analysis/common/experiment.h"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

#include "analysis/common/rows.h"
#include "analysis/sql_sources.h"
#include "core/common/error.h"

namespace tracer::analysis {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool Matches(const ExperimentSummary& e, const ExperimentSelector& s) {
  if (s.id && e.id != *s.id) return false;
  if (!s.spec_hash_prefix.empty() && Lower(e.spec_hash).rfind(Lower(s.spec_hash_prefix), 0) != 0) return false;
  return s.name.empty() || e.name == s.name;
}

// "id 3, spec hash prefix 3f2a, the name 'x'": what was asked for.
std::string Describe(const ExperimentSelector& s) {
  std::vector<std::string> parts;
  if (s.id) parts.push_back(fmt::format("id {}", *s.id));
  if (!s.spec_hash_prefix.empty()) parts.push_back("spec hash prefix " + s.spec_hash_prefix);
  if (!s.name.empty()) parts.push_back("the name '" + s.name + "'");
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

}  // namespace

std::vector<ExperimentSummary> ListExperiments(ResultStore& store) {
  std::vector<ExperimentSummary> out;
  for (const QueryRows::Row r : RunQuery(store, sql::k_experiments_sql)) {
    ExperimentSummary e;
    e.id = r.Int("experiment_id");
    e.name = r.Text("name");
    e.spec_file = r.Text("spec_file");
    e.spec_hash = r.Text("spec_hash");
    e.git_commit = r.Text("git_commit");
    e.tracer_version = r.Text("tracer_version");
    e.created_utc = r.Text("created_utc");
    e.seed = r.Int("seed");
    e.episodes = r.Int("episodes");
    e.episodes_done = r.Int("episodes_done");
    out.push_back(std::move(e));
  }
  return out;
}

std::string RenderExperimentList(const std::vector<ExperimentSummary>& experiments) {
  std::string out = fmt::format("  {:>4}  {:<12}  {:<20}  {:<15}  {}", "id", "spec hash", "created_utc",
                                "episodes (done)", "name");
  for (const ExperimentSummary& e : experiments)
    out += fmt::format("\n  {:>4}  {:<12}  {:<20}  {:<15}  {}", e.id, e.spec_hash.substr(0, 12), e.created_utc,
                       fmt::format("{} ({})", e.episodes, e.episodes_done), e.name);
  return out;
}

ExperimentSummary SelectExperiment(ResultStore& store, const ExperimentSelector& selector) {
  const std::vector<ExperimentSummary> all = ListExperiments(store);
  if (all.empty()) throw InputError("the database holds no experiment");
  std::vector<ExperimentSummary> hits;
  std::copy_if(all.begin(), all.end(), std::back_inserter(hits),
               [&](const ExperimentSummary& e) { return Matches(e, selector); });
  if (hits.size() == 1) return hits.front();
  const std::string asked = Describe(selector);
  if (hits.empty())
    throw InputError(fmt::format("no experiment matches {}; the database holds:\n{}", asked,
                                 RenderExperimentList(all)));
  if (asked.empty())
    throw InputError(fmt::format("the database holds {} experiments; select one with --experiment-id or "
                                 "--spec-hash:\n{}",
                                 hits.size(), RenderExperimentList(hits)));
  throw InputError(fmt::format("{} experiments match {}; select one with --experiment-id or --spec-hash:\n{}",
                               hits.size(), asked, RenderExperimentList(hits)));
}

std::string SelectorArguments(const ExperimentSummary& e) { return fmt::format("--experiment-id {}", e.id); }

}  // namespace tracer::analysis
