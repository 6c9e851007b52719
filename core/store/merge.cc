// ResultStore::MergeShard: `tracer merge` of shard databases written by
// `tracer run --task-index/--task-count` (docs/scaling.md).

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
// schema version, exactly one experiment, of the expected spec.
ShardIdentity CheckShardFile(const fs::path& shard, int schema_version, const std::string& expected_hash) {
  const std::string p = shard.string();
  auto in = ResultStore::Open(shard, ResultStore::Access::kReadOnly);
  if (in->schema_version() != schema_version)
    throw StoreError(p + ": expected schema version " + std::to_string(schema_version) + ", found " +
                     std::to_string(in->schema_version()));
  const QueryResult x = in->Query("SELECT spec_hash, coalesce(identity_hash, '') AS identity_hash FROM experiment");
  if (x.rows.size() != 1)
    throw StoreError(p + ": expected a shard holding exactly one experiment, found " + std::to_string(x.rows.size()));
  ShardIdentity id{std::get<std::string>(x.rows[0][0]), std::get<std::string>(x.rows[0][1])};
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
  c.Exec(
      "INSERT INTO experiment (name, spec_file, spec_json, spec_hash, overrides_json, seed, git_commit, "
      "tracer_version, constants_json, created_utc, identity_hash, spec_path) SELECT name, spec_file, spec_json, "
      "spec_hash, overrides_json, seed, git_commit, tracer_version, constants_json, created_utc, identity_hash, "
      "spec_path FROM shard.experiment");
  const std::string new_id =
      "(SELECT experiment_id FROM main.experiment WHERE spec_hash = (SELECT spec_hash FROM shard.experiment))";
  c.Exec("INSERT INTO plugin (experiment_id, name, layer, version, build_id, path, sha256) SELECT " + new_id +
         ", name, layer, version, build_id, path, sha256 FROM shard.plugin ORDER BY plugin_id");
  c.Exec("INSERT INTO condition (experiment_id, name, objective_plugin, interaction_plugin, strategy_plugin, "
         "eta_m, eta_s, eta_e, spec_json, role, theta_bounds_json, execution_plugin) SELECT " + new_id +
         ", name, objective_plugin, interaction_plugin, strategy_plugin, eta_m, eta_s, eta_e, spec_json, role, "
         "theta_bounds_json, execution_plugin FROM shard.condition ORDER BY condition_id");
  c.Exec("INSERT INTO context (experiment_id, name, terrain_type, terrain_seed, friction, payload_kg, spec_json) "
         "SELECT " + new_id + ", name, terrain_type, terrain_seed, friction, payload_kg, spec_json FROM "
         "shard.context ORDER BY context_id");
  c.Exec("INSERT INTO param (experiment_id, scope, name, value_json, unit, sha256) SELECT " + new_id +
         ", scope, name, value_json, unit, sha256 FROM shard.param");
  c.Exec("INSERT INTO input_file (experiment_id, pointer, path, sha256) SELECT " + new_id +
         ", pointer, path, sha256 FROM shard.input_file ORDER BY rowid");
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

std::pair<std::string, int> ResultStore::MergeShard(const fs::path& shard, const std::string& expected_hash) {
  const ShardIdentity id = CheckShardFile(shard, schema_version_, expected_hash);
  {
    Statement a = c_->Prepare("ATTACH DATABASE ? AS shard");
    a.Bind(1, shard.string());
    a.Run();
  }
  int added = 0;
  try {
    Transaction tx(*c_);
    MergeExperimentRows(*c_, shard, id);
    added = MergeEpisodeRows(*c_);
    tx.Commit();
  } catch (...) {
    try {
      c_->Exec("DROP TABLE IF EXISTS temp.episode_map");
      c_->Exec("DETACH DATABASE shard");
    } catch (...) {
    }
    throw;
  }
  c_->Exec("DETACH DATABASE shard");
  return {id.spec_hash, added};
}

}  // namespace tracer
