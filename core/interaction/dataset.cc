#include "core/interaction/dataset.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <variant>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/input_file.h"
#include "core/interaction/response_model.h"
#include "core/model/stored_context.h"
#include "core/model/terrain.h"
#include "core/layers/theta.h"
#include "core/store/result_store.h"
#include "core/store/sql_value.h"
#include "core/records/records.h"

namespace tracer {

std::size_t ResponseDataset::rows() const {
  std::size_t n = 0;
  for (const ResponseEpisode& e : episodes) n += e.rows.size();
  return n;
}

InteractionHistory ResponseEpisode::HistoryAt(std::size_t i, int intervals) const {
  InteractionHistory h;
  const std::size_t k = std::min<std::size_t>(i, static_cast<std::size_t>(std::max(intervals, 0)));
  for (std::size_t j = i - k; j <= i; ++j) h.observations.push_back(rows[j].observation);
  for (std::size_t j = i - k; j < i; ++j) {
    h.actions.push_back(rows[j].theta);
    h.responses.push_back(rows[j].response);
  }
  return h;
}

ResponseDataset LoadResponseDataset(const std::filesystem::path& db, const std::string& experiment) {
  if (const std::string problem = DatabaseFileProblem(db); !problem.empty())
    throw InputError(db.string() + ": expected a result database (tracer run), found " + problem);
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  const QueryResult experiments = store->Query(
      "SELECT experiment_id, name, coalesce(identity_hash, spec_hash) FROM experiment ORDER BY experiment_id");
  std::vector<std::vector<SqlValue>> picked;
  for (const auto& row : experiments.rows)
    if (experiment.empty() || SqlText(row[1]) == experiment) picked.push_back(row);
  if (picked.size() != 1)
    throw InputError(db.string() + ": expected exactly one experiment" +
                     (experiment.empty() ? std::string() : " named '" + experiment + "'") + ", found " +
                     std::to_string(picked.size()));
  ResponseDataset data;
  data.db = db;
  data.experiment = SqlText(picked[0][1]);
  data.identity_hash = SqlText(picked[0][2]);
  // Decisions with their response and observation, episode by episode.
  const QueryResult rows = store->Query(
      "SELECT d.episode_id, d.step, c.name, " + ThetaList("d.") +
          ", r.r_v_forward_mps, r.r_yaw_rate_radps, r.r_height_m, r.r_slip_mps, r.r_power_W, r.r_sinkage_m, r.o_json, "
          "r.z_json "
      "FROM decision d JOIN decision_response r USING (episode_id, step) JOIN episode e USING (episode_id) "
      "JOIN context c ON c.context_id = e.context_id WHERE e.experiment_id = :x ORDER BY d.episode_id, d.step",
      {{":x", picked[0][0]}});
  // Each context's true properties, from its stored spec.
  std::map<std::string, std::vector<double>> truth;
  for (const auto& v : store->Query("SELECT name, spec_json FROM context WHERE experiment_id = :x",
                                    {{":x", picked[0][0]}}).rows) {
    TerrainContext ctx;
    if (const std::string why = ParseStoredContext(SqlText(v[0]), SqlText(v[1]), ctx); !why.empty())
      throw InputError(db.string() + ": context '" + SqlText(v[0]) + "': " + why);
    truth[SqlText(v[0])] = PrivilegedFeatures(ctx.Features());
  }
  std::map<std::int64_t, std::size_t> index;
  for (const auto& v : rows.rows) {
    ResponseSampleRow r;
    r.episode_id = std::get<std::int64_t>(v[0]);
    r.step = static_cast<int>(std::get<std::int64_t>(v[1]));
    r.context = SqlText(v[2]);
    r.privileged = truth.at(r.context);
    const std::string at = db.string() + ": episode " + std::to_string(r.episode_id) + " step " + std::to_string(r.step);
    // A fit of non-finite data gives a model of nulls: refuse it here. An
    // optional component of Θ is NULL where the Strategy left it unset.
    constexpr std::size_t kTheta0 = 3, kResponse0 = kTheta0 + kThetaComponents.size();
    for (std::size_t k = kTheta0; k < kResponse0 + Response::kSize; ++k) {
      const bool unset = k < kResponse0 && kThetaComponents[k - kTheta0].optional &&
                         std::holds_alternative<std::monostate>(v[k]);
      if (!unset && !std::isfinite(SqlReal(v[k])))
        throw InputError(at + ": " + rows.columns[k] + ": expected a finite number, found " + DescribeStored(v[k]));
    }
    for (std::size_t k = 0; k < kThetaComponents.size(); ++k)
      kThetaComponents[k].set(r.theta, AsOptionalReal(v[kTheta0 + k]));
    for (int c = 0; c < Response::kSize; ++c) r.response.values[c] = SqlReal(v[kResponse0 + c]);
    const std::string where = at + ": o_json";
    r.observation = ObservationFromJson(SqlText(v[kResponse0 + Response::kSize]), where);
    for (const auto& z : nlohmann::json::parse(SqlText(v[kResponse0 + Response::kSize + 1]), nullptr, false))
      if (z.is_number()) r.stored_z.push_back(z.get<double>());
    auto [it, inserted] = index.try_emplace(r.episode_id, data.episodes.size());
    if (inserted) data.episodes.emplace_back();
    ResponseEpisode& e = data.episodes[it->second];
    if (!e.rows.empty()) r.observation.previous_action = e.rows.back().theta;
    e.rows.push_back(std::move(r));
  }
  if (data.rows() == 0)
    throw InputError(db.string() + ": experiment '" + data.experiment +
                     "' holds no decisions with a stored response (schema 6 or newer runs)");
  return data;
}

}  // namespace tracer
