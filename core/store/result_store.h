#pragma once
// The result database: experiments, plugins, conditions, contexts, params,
// episodes with their decision, solver and metric rows. Opening applies the
// numbered migrations; a database from a newer schema, or a file that is not
// a TRACER database, is refused with a StoreError before anything is written.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "core/layers/messages.h"
#include "core/records/record_fields.h"
#include "core/records/records.h"

namespace tracer {

namespace store {
class Connection;
}

struct ExperimentRecord {
  std::string name;
  std::string spec_file;
  std::string spec_json;       ///< effective spec (after --set), canonical JSON
  std::string spec_hash;       ///< SHA-256 of spec_json
  std::string overrides_json;  ///< the --set overrides as a JSON array of strings
  std::int64_t seed = 0;
  std::string git_commit;
  std::string tracer_version;
  std::string constants_json;  ///< fixed constants (metrics etc.) in force
  std::string identity_hash;   ///< spec text + input files + plugins (ExperimentSpec::identity_hash)
  std::string spec_path;       ///< absolute path of the spec file; empty: unknown (a spec built in memory)
};

/// A file the experiment read, with the SHA-256 of its contents.
struct InputFileRecord {
  std::string pointer, path, sha256;
};

/// What an experiment's results depend on besides the spec text, as stored.
struct StoredInputs {
  std::string identity_hash;  ///< empty for experiments stored before schema v5
  std::vector<InputFileRecord> files;
  std::map<std::string, std::string> plugin_sha256;  ///< plugin name -> SHA-256
};

struct PluginRecord {
  std::string name, layer, version, build_id, path, sha256;
};

struct ConditionRecord {
  std::string name, objective_plugin, interaction_plugin, strategy_plugin;
  std::array<double, 3> eta{1.0 / 3, 1.0 / 3, 1.0 / 3};
  std::string spec_json;
  std::string role;               ///< RoleName (core/records/role.h); empty: none
  std::string theta_bounds_json;  ///< {"v_x_mps": [lower, upper], ...}; empty: unknown
  std::string execution_plugin;   ///< the Execution it runs (its own or the experiment's)
};

struct ContextRecord {
  std::string name, terrain_type;
  std::int64_t terrain_seed = 0;
  double friction = 1.0, payload_kg = 0.0;
  std::string spec_json;
};

struct ParamRecord {
  std::string scope, name, value_json, unit;
  std::string sha256;  ///< a file parameter: SHA-256 of the file's contents; else empty
};

/// Ids of an experiment's rows, by name.
struct ExperimentIds {
  std::int64_t experiment_id = 0;
  std::map<std::string, std::int64_t> condition_id, context_id;
};

/// A generic query result, for analysis code (no SQLite types leak out).
/// A query result's value: NULL, an integer, a real or text (the values a
/// record field holds, core/records/record_fields.h).
using SqlValue = FieldValue;
struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<SqlValue>> rows;
};

/// The mean Strategy action Θ over every decision of an experiment's
/// finished episodes (the Fixed baseline's command).
struct MeanAction {
  /// Each component's mean over the decisions that carry it; an optional
  /// component none carries (a 3-D Strategy's gait) is left unset.
  StrategyAction theta;
  std::int64_t n_decisions = 0, n_episodes = 0;
};

struct StoreInfo {
  std::string path;
  int schema_version = 0;
  std::string journal_mode;
  struct Experiment {
    std::int64_t id;
    std::string name, spec_hash, created_utc, git_commit;
    std::int64_t conditions, contexts, episodes, episodes_failed, decisions;
  };
  std::vector<Experiment> experiments;
};

class ResultStore {
 public:
  enum class Access { kReadOnly, kReadWrite };

  /// Opens (kReadWrite: creating and migrating as needed) the database.
  /// Throws StoreError for a newer schema, a non-database file or a foreign
  /// SQLite database, naming the file, expected and found.
  static std::unique_ptr<ResultStore> Open(const std::filesystem::path& path, Access access);
  ~ResultStore();

  int schema_version() const { return schema_version_; }
  StoreInfo Info();

  /// The experiment with this spec hash, if stored.
  std::optional<ExperimentIds> FindExperiment(const std::string& spec_hash);

  /// Inserts an experiment with its plugins, conditions, contexts and params
  /// in one transaction and returns the new ids. When the spec hash is
  /// already stored (another run of the same spec on this database got there
  /// first) nothing is written and the stored ids are returned.
  ExperimentIds InsertExperiment(const ExperimentRecord& e, const std::vector<PluginRecord>& plugins,
                                 const std::vector<ConditionRecord>& conditions,
                                 const std::vector<ContextRecord>& contexts,
                                 const std::vector<ParamRecord>& params,
                                 const std::vector<InputFileRecord>& input_files = {});

  /// The identity, input files and plugin hashes stored with an experiment.
  StoredInputs InputsOf(std::int64_t experiment_id);

  /// (condition_id, context_id, repeat_index) -> status of every stored episode.
  using EpisodeKey = std::tuple<std::int64_t, std::int64_t, int>;
  std::map<EpisodeKey, EpisodeStatus> StoredEpisodes(std::int64_t experiment_id);

  /// Writes the episode and all its rows in one transaction; returns its id.
  /// For an episode already stored (same experiment, condition, context and
  /// repeat): kFail is a StoreError; kSkip writes nothing and returns 0 (two
  /// runs writing one database at once each skip what the other stored;
  /// episodes are deterministic, so the rows are the same);
  /// kReplaceUnfinished replaces a stored failed or timed-out episode and
  /// all its rows (in the same transaction) and skips a done one.
  enum class IfStored { kFail, kSkip, kReplaceUnfinished };
  std::int64_t WriteEpisode(const EpisodeRecord& episode, IfStored if_stored = IfStored::kFail);

  /// True when that episode is stored (with `finished_only`: with status done).
  bool HasEpisode(std::int64_t experiment_id, std::int64_t condition_id, std::int64_t context_id, int repeat_index,
                  bool finished_only = false);

  /// MeanAction over the episodes of `experiment_id` whose status is done.
  MeanAction MeanActionOfFinishedEpisodes(std::int64_t experiment_id);

  /// The training run with this spec hash, inserted when absent; returns its id.
  std::int64_t FindOrInsertTrainingRun(const std::string& name, const std::string& spec_json,
                                       const std::string& spec_hash, const std::string& algorithm,
                                       const std::string& options_json, const std::string& git_commit);
  /// Replaces the rows of that iteration (a resumed run may redo the last
  /// one): its curve row and one row per rollout, in one transaction.
  void WriteTrainingIteration(std::int64_t run_id, const TrainingIterationRecord& r,
                              const std::vector<TrainingRolloutRecord>& rollouts);

  /// Merges a shard database (written by `tracer run --task-index`) into this
  /// one: the shard must be a TRACER database at this schema version holding
  /// exactly one experiment whose spec hash is `expected_hash` (when not
  /// empty). Ids are remapped; episodes already present are skipped, so
  /// merging a shard twice adds nothing. One transaction per shard.
  /// Returns (spec hash, episodes added). Throws StoreError naming the file.
  std::pair<std::string, int> MergeShard(const std::filesystem::path& shard, const std::string& expected_hash);
  /// Merges a shard holding several experiments (written by `tracer diagnose
  /// --task-index`: one counterfactual experiment per context), each as
  /// MergeShard does: experiments absent here are added in the shard's id
  /// order, present ones must have the same inputs; episodes already present
  /// are skipped. Returns the episodes added.
  int MergeShardExperiments(const std::filesystem::path& shard);

  /// Runs a query (analysis). `params` bind named parameters such as
  /// ":experiment"; names the statement does not use are ignored. Throws
  /// StoreError on SQL errors.
  QueryResult Query(const std::string& sql, const std::map<std::string, SqlValue>& params = {});

  /// Called around the commit of every episode WriteEpisode writes: `before`
  /// once its rows are inserted (inside the transaction), `after` once it is
  /// committed. The kill-and-resume test uses them to land kills inside a
  /// commit (tests/experiment/kill_resume_runner.cc); unset: nothing.
  struct CommitObserver {
    std::function<void()> before, after;
  };
  void ObserveCommits(CommitObserver observer) { commit_observer_ = std::move(observer); }

 private:
  ResultStore(std::unique_ptr<store::Connection> c, int version);
  std::unique_ptr<store::Connection> c_;
  int schema_version_;
  CommitObserver commit_observer_;
};

/// "2026-12-14T19:53:00Z".
std::string UtcNowIso8601();

}  // namespace tracer
