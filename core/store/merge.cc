// ResultStore::MergeShard: `tracer merge` of shard databases written by
// `tracer run --task-index/--task-count`, and MergeShardExperiments: of the
// shards of `tracer diagnose --task-index/--task-count`, which hold one
// counterfactual experiment per context each (docs/scaling.md).

#include <vector>

#include "core/common/error.h"
#include "core/store/result_store.h"
#include "core/store/sqlite.h"

namespace tracer {

namespace fs = std::filesystem;
using store::Connection;
using store::Statement;
using store::Transaction;

namespace {

struct ShardIdentity {
  std::string spec_hash, identity_hash;
};

// Every check Open does (not SQLite, foreign, newer schema), then: this
// schema version; the shard's experiments in id order (the order a
// single-process run stored them in).
std::vector<ShardIdentity> ShardExperiments(const fs::path& shard, int schema_version) {
  const std::string p = shard.string();
  auto in = ResultStore::Open(shard, ResultStore::Access::kReadOnly);
  if (in->schema_version() != schema_version)
    throw StoreError(p + ": expected schema version " + std::to_string(schema_version) + ", found " +
                     std::to_string(in->schema_version()));
  const QueryResult x = in->Query(
      "SELECT spec_hash, coalesce(identity_hash, '') AS identity_hash FROM experiment ORDER BY experiment_id");
  std::vector<ShardIdentity> out;
  for (const auto& row : x.rows) out.push_back({std::get<std::string>(row[0]), std::get<std::string>(row[1])});
  return out;
}

// A sweep's shard: exactly one experiment, of the expected spec.
ShardIdentity CheckShardFile(const fs::path& shard, int schema_version, const std::string& expected_hash) {
  const std::string p = shard.string();
  const std::vector<ShardIdentity> x = ShardExperiments(shard, schema_version);
  if (x.size() != 1)
    throw StoreError(p + ": expected a shard holding exactly one experiment, found " + std::to_string(x.size()) +
                     (x.size() > 1 ? " (the shards of `tracer diagnose` hold several: tracer merge --several-experiments)"
                                   : ""));
  const ShardIdentity& id = x.front();
  if (!expected_hash.empty() && id.spec_hash != expected_hash)
    throw StoreError(p + ": expected a shard of spec " + expected_hash.substr(0, 12) + ", found spec " +
                     id.spec_hash.substr(0, 12) + " (shards of different specs cannot be merged)");
  return id;
}

// The experiment's own rows, when this database does not hold it yet; when
// it does, the shard must have been run with the same inputs.
void MergeExperimentRows(Connection& c, const fs::path& shard, const ShardIdentity& id) {
  Statement s = c.Prepare("SELECT coalesce(identity_hash, '') AS identity_hash FROM experiment WHERE spec_hash = ?");
  s.Bind(1, id.spec_hash);
  if (s.Step()) {
    const std::string mine = s.Text("identity_hash");
    if (mine != id.identity_hash)
      throw StoreError(shard.string() + ": expected a shard run with the inputs of the experiment already merged "
                       "(identity " + mine.substr(0, 12) + "), found identity " + id.identity_hash.substr(0, 12) +
                       ": a robot, policy, model file or plugin differs between the shards");
    return;
  }
  // Each statement copies the rows of this experiment (?1 = its spec hash).
  const auto copy = [&](const std::string& sql) {
    Statement q = c.Prepare(sql);
    q.Bind(1, id.spec_hash);
    q.Run();
  };
  copy("INSERT INTO experiment (name, spec_file, spec_json, spec_hash, overrides_json, seed, git_commit, "
       "tracer_version, constants_json, created_utc, identity_hash, spec_path) SELECT name, spec_file, spec_json, "
       "spec_hash, overrides_json, seed, git_commit, tracer_version, constants_json, created_utc, identity_hash, "
       "spec_path FROM shard.experiment WHERE spec_hash = ?1");
  const std::string new_id = "(SELECT experiment_id FROM main.experiment WHERE spec_hash = ?1)";
  const std::string of_shard = " WHERE experiment_id = (SELECT experiment_id FROM shard.experiment WHERE spec_hash = ?1)";
  copy("INSERT INTO plugin (experiment_id, name, layer, version, build_id, path, sha256) SELECT " + new_id +
       ", name, layer, version, build_id, path, sha256 FROM shard.plugin" + of_shard + " ORDER BY plugin_id");
  copy("INSERT INTO condition (experiment_id, name, objective_plugin, interaction_plugin, strategy_plugin, "
       "eta_m, eta_s, eta_e, spec_json, role, theta_bounds_json, execution_plugin) SELECT " + new_id +
       ", name, objective_plugin, interaction_plugin, strategy_plugin, eta_m, eta_s, eta_e, spec_json, role, "
       "theta_bounds_json, execution_plugin FROM shard.condition" + of_shard + " ORDER BY condition_id");
  copy("INSERT INTO context (experiment_id, name, terrain_type, terrain_seed, friction, payload_kg, spec_json) "
       "SELECT " + new_id + ", name, terrain_type, terrain_seed, friction, payload_kg, spec_json FROM "
       "shard.context" + of_shard + " ORDER BY context_id");
  copy("INSERT INTO param (experiment_id, scope, name, value_json, unit, sha256) SELECT " + new_id +
       ", scope, name, value_json, unit, sha256 FROM shard.param" + of_shard);
  copy("INSERT INTO input_file (experiment_id, pointer, path, sha256) SELECT " + new_id +
       ", pointer, path, sha256 FROM shard.input_file" + of_shard + " ORDER BY rowid");
}

// Episode ids keep their trial index under the new experiment id
// (DeterministicEpisodeId), so a merged database equals a single run.
// Episodes already present are skipped: merging a shard twice adds nothing.
int MergeEpisodeRows(Connection& c) {
  c.Exec(R"SQL(
    CREATE TEMP TABLE episode_map AS
    SELECT se.episode_id AS old_id,
           mx.experiment_id * 10000000 + (se.episode_id - sx.experiment_id * 10000000) AS new_id,
           mx.experiment_id AS experiment_id, mk.condition_id AS condition_id, mc.context_id AS context_id
    FROM shard.episode se
    JOIN shard.experiment sx ON sx.experiment_id = se.experiment_id
    JOIN main.experiment mx ON mx.spec_hash = sx.spec_hash
    JOIN shard.condition sk ON sk.condition_id = se.condition_id
    JOIN main.condition mk ON mk.experiment_id = mx.experiment_id AND mk.name = sk.name
    JOIN shard.context sc ON sc.context_id = se.context_id
    JOIN main.context mc ON mc.experiment_id = mx.experiment_id AND mc.name = sc.name
    WHERE NOT EXISTS (SELECT 1 FROM main.episode me WHERE me.experiment_id = mx.experiment_id
                      AND me.condition_id = mk.condition_id AND me.context_id = mc.context_id
                      AND me.repeat_index = se.repeat_index))SQL");
  // Every column by name, from the record tables (core/records/record_fields.h).
  std::string episode_columns, episode_values;
  for (const auto& f : EpisodeFields()) {
    if (f.name == "episode_id" || f.name == "experiment_id" || f.name == "condition_id" || f.name == "context_id")
      continue;  // the new ids come from episode_map
    episode_columns += ", " + f.name;
    episode_values += ", e." + f.name;
  }
  c.Exec("INSERT INTO main.episode (episode_id, experiment_id, condition_id, context_id" + episode_columns +
         ", finished_utc) SELECT m.new_id, m.experiment_id, m.condition_id, m.context_id" + episode_values +
         ", e.finished_utc FROM shard.episode e JOIN episode_map m ON m.old_id = e.episode_id ORDER BY m.new_id");
  const int added = static_cast<int>(c.QueryInt("SELECT changes()"));
  c.Exec("INSERT INTO main.decision (episode_id, " + FieldList(DecisionFields()) + ") SELECT m.new_id, " +
         FieldList(DecisionFields(), "d.") + " FROM shard.decision d JOIN episode_map m ON m.old_id = d.episode_id");
  c.Exec("INSERT INTO main.decision_response (episode_id, step, " + FieldList(DecisionResponseFields()) +
         ") SELECT m.new_id, r.step, " + FieldList(DecisionResponseFields(), "r.") +
         " FROM shard.decision_response r JOIN episode_map m ON m.old_id = r.episode_id");
  c.Exec("INSERT INTO main.decision_signal (episode_id, step, layer, name, value) SELECT m.new_id, x.step, x.layer, "
         "x.name, x.value FROM shard.decision_signal x JOIN episode_map m ON m.old_id = x.episode_id");
  c.Exec("INSERT INTO main.solver_stat (episode_id, seq, t_s, status, converged, used_fallback, iterations, "
         "solve_time_ms, cost, constraint_violation) SELECT m.new_id, s.seq, s.t_s, s.status, s.converged, "
         "s.used_fallback, s.iterations, s.solve_time_ms, s.cost, s.constraint_violation FROM shard.solver_stat s "
         "JOIN episode_map m ON m.old_id = s.episode_id");
  c.Exec("INSERT INTO main.metric (episode_id, name, value, unit) SELECT m.new_id, x.name, x.value, x.unit FROM "
         "shard.metric x JOIN episode_map m ON m.old_id = x.episode_id");
  c.Exec("DROP TABLE episode_map");
  return added;
}

}  // namespace

namespace {

// Attaches the shard, merges the experiments `ids` and every episode of the
// shard in one transaction, detaches it; returns the episodes added.
int MergeAttached(Connection& c, const fs::path& shard, const std::vector<ShardIdentity>& ids) {
  {
    Statement a = c.Prepare("ATTACH DATABASE ? AS shard");
    a.Bind(1, shard.string());
    a.Run();
  }
  int added = 0;
  try {
    Transaction tx(c);
    for (const ShardIdentity& id : ids) MergeExperimentRows(c, shard, id);
    added = MergeEpisodeRows(c);
    tx.Commit();
  } catch (...) {
    try {
      c.Exec("DROP TABLE IF EXISTS temp.episode_map");
      c.Exec("DETACH DATABASE shard");
    } catch (...) {
    }
    throw;
  }
  c.Exec("DETACH DATABASE shard");
  return added;
}

}  // namespace

std::pair<std::string, int> ResultStore::MergeShard(const fs::path& shard, const std::string& expected_hash) {
  const ShardIdentity id = CheckShardFile(shard, schema_version_, expected_hash);
  return {id.spec_hash, MergeAttached(*c_, shard, {id})};
}

int ResultStore::MergeShardExperiments(const fs::path& shard) {
  const std::vector<ShardIdentity> ids = ShardExperiments(shard, schema_version_);
  if (ids.empty()) throw StoreError(shard.string() + ": expected a shard holding experiments, found none");
  return MergeAttached(*c_, shard, ids);
}

}  // namespace tracer
