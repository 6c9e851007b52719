#include "core/store/result_store.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/store/schema.h"
#include "core/layers/theta.h"
#include "core/records/record_fields.h"
#include "core/store/sql_value.h"
#include "core/store/sqlite.h"

namespace tracer {

using store::Connection;
using store::Statement;
using store::Transaction;

namespace fs = std::filesystem;

std::string DescribeStored(const SqlValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "NULL";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* s = std::get_if<std::string>(&v)) return "'" + *s + "'";
  const double d = std::get<double>(v);
  if (std::isinf(d)) return d > 0 ? "+inf" : "-inf";
  if (std::isnan(d)) return "NaN";
  return FormatReal(d);
}

std::string UtcNowIso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

// SQLite files start with this 16-byte header; checking it first gives a
// clear message for a stray file instead of SQLite's "file is not a database".
bool LooksLikeSqlite(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char head[16] = {};
  in.read(head, 16);
  if (in.gcount() == 0) return true;  // empty file: SQLite treats it as a new database
  return in.gcount() == 16 && std::string(head, 15) == "SQLite format 3";
}

// After the migrations: a column a record table declares and the database
// lacks is added (NULL for the rows already there), and every view whose
// stored definition differs from the current one is re-created. Under the
// write lock, and a no-op (one read) when everything is current.
bool DeclaredSchemaCurrent(Connection& c) {
  for (const store::DeclaredColumn& col : store::DeclaredColumns()) {
    Statement s = c.Prepare("SELECT 1 FROM pragma_table_info(?) WHERE name = ?");
    s.Bind(1, col.table).Bind(2, col.name);
    if (!s.Step()) return false;
  }
  for (const store::ViewDefinition& v : store::CurrentViews()) {
    Statement s = c.Prepare("SELECT sql FROM sqlite_schema WHERE type = 'view' AND name = ?");
    s.Bind(1, v.name);
    if (!s.Step() || s.ColumnText(0) != v.sql) return false;
  }
  return true;
}

void SyncDeclaredSchema(Connection& c) {
  if (DeclaredSchemaCurrent(c)) return;
  Transaction tx(c);
  for (const store::DeclaredColumn& col : store::DeclaredColumns()) {
    Statement s = c.Prepare("SELECT 1 FROM pragma_table_info(?) WHERE name = ?");
    s.Bind(1, col.table).Bind(2, col.name);
    if (!s.Step()) c.Exec("ALTER TABLE " + col.table + " ADD COLUMN " + col.name + " " + col.sql_type);
  }
  for (const store::ViewDefinition& v : store::CurrentViews()) {
    Statement s = c.Prepare("SELECT sql FROM sqlite_schema WHERE type = 'view' AND name = ?");
    s.Bind(1, v.name);
    if (s.Step() && s.ColumnText(0) == v.sql) continue;
    c.Exec("DROP VIEW IF EXISTS " + v.name);
    c.Exec(v.sql);
  }
  tx.Commit();
}

// Read-only: a view this build defines that the file lacks or holds in an
// older form is created for this connection only (TEMP, which shadows the
// stored one), so reports read an older database through today's views
// without writing to it. A view over a column the file does not have yet
// (added on write-open) is left out.
void TempViewsForReading(Connection& c) {
  for (const store::ViewDefinition& v : store::CurrentViews()) {
    Statement s = c.Prepare("SELECT sql FROM sqlite_schema WHERE type = 'view' AND name = ?");
    s.Bind(1, v.name);
    if (s.Step() && s.ColumnText(0) == v.sql) continue;
    const std::string prefix = "CREATE VIEW ";
    if (v.sql.rfind(prefix, 0) != 0) continue;
    try {
      c.Exec("CREATE TEMP VIEW " + v.sql.substr(prefix.size()));
    } catch (const StoreError&) {
    }
  }
}

void Migrate(Connection& c, int from) {
  for (const auto& m : store::Migrations()) {
    if (m.version <= from) continue;
    Transaction tx(c);
    // Two runs creating the same database at once both read version 0
    // before either migrated: re-read under the write lock and skip what
    // the other one applied (else: "table experiment already exists").
    if (c.QueryInt("PRAGMA user_version") >= m.version) continue;
    c.Exec(m.sql);
    c.Exec("PRAGMA user_version = " + std::to_string(m.version));
    tx.Commit();
  }
}

}  // namespace

ResultStore::ResultStore(std::unique_ptr<Connection> c, int version) : c_(std::move(c)), schema_version_(version) {}
ResultStore::~ResultStore() = default;

namespace {

// Schema version and number of schema objects, read in one statement: one
// consistent snapshot (two separate reads could straddle another process's
// migration commit and see version 0 with its tables, i.e. a "foreign"
// database).
struct SchemaSnapshot {
  int version = 0;
  std::int64_t objects = 0;
};

SchemaSnapshot Inspect(Connection& conn) {
  Statement s = conn.Prepare(
      "SELECT (SELECT user_version FROM pragma_user_version) AS version, (SELECT count(*) FROM sqlite_schema) AS objects");
  if (!s.Step()) throw StoreError(conn.path() + ": cannot read the schema version");
  return {static_cast<int>(s.Int("version")), s.Int("objects")};
}

void RefuseForeignOrNewer(const std::string& p, const SchemaSnapshot& seen) {
  const int current = store::CurrentSchemaVersion();
  if (seen.version > current)
    throw StoreError(p + ": database schema version " + std::to_string(seen.version) +
                     " is newer than this tracer supports (expected at most " + std::to_string(current) +
                     "); upgrade tracer. The file was not modified.");
  if (seen.version == 0 && seen.objects > 0)
    throw StoreError(p + ": expected a TRACER database (schema version >= 1), found an SQLite database with " +
                     std::to_string(seen.objects) + " foreign objects and no schema version. The file was not modified.");
}

// Inspects an existing file in SQLite's immutable mode, which takes no lock
// and creates no -wal/-shm file: refusing a newer-schema or foreign database
// then leaves its folder exactly as it was (a normal connection would
// create, and a read-only one leave behind, -wal and -shm files). It reads
// only the main file, not a WAL a writer may hold, so it is used only to
// refuse; an error here falls through to the normal open.
void RefuseWithoutTouching(const fs::path& path) {
  if (!fs::exists(path) || fs::file_size(path) == 0) return;
  std::optional<SchemaSnapshot> seen;
  try {
    Connection probe(path.string(), Connection::Mode::kReadOnlyImmutable);
    seen = Inspect(probe);
  } catch (const StoreError&) {
  }
  if (seen) RefuseForeignOrNewer(path.string(), *seen);
}

// Refuses an unwritable database before SQLite silently falls back to
// read-only and before the runner starts any episode (it opens the store
// first). access(2) reports read-only mounts (EROFS) and immutable files
// (chattr +i, EPERM) for root too, for whom chmod does not prevent writing.
// SQLite also needs to create <db>-wal and <db>-shm in the folder.
void RefuseUnwritable(const fs::path& path, const fs::path& folder, bool exists) {
  const std::string p = path.string();
  if (exists && ::access(p.c_str(), W_OK) != 0)
    throw StoreError(p + ": cannot write the database: " + std::strerror(errno) +
                     " (read-only file, file system or immutable file). The file was not modified.");
  if (::access(folder.c_str(), W_OK) != 0)
    throw StoreError(p + ": cannot write in the database's folder " + folder.string() + ": " + std::strerror(errno) +
                     " (SQLite creates " + path.filename().string() + "-wal and -shm next to the database)." +
                     (exists ? " The file was not modified." : ""));
}

std::unique_ptr<Connection> OpenReadOnly(const fs::path& path, const fs::path& folder) {
  const std::string p = path.string();
  try {
    auto c = std::make_unique<Connection>(p, Connection::Mode::kReadOnly);
    Inspect(*c);
    return c;
  } catch (const StoreError&) {
    // A WAL database on read-only media cannot be read without its -shm
    // file, which SQLite cannot create there ("unable to open database
    // file"). Reading it as immutable is honest only when nobody can write
    // it: no -wal/-shm exists and none can be created in the folder, so no
    // writer can be active.
    const bool no_writer = ::access(folder.c_str(), W_OK) != 0 && !fs::exists(p + "-wal") && !fs::exists(p + "-shm");
    if (!no_writer) throw;
    return std::make_unique<Connection>(p, Connection::Mode::kReadOnlyImmutable);
  }
}

// WAL: readers never block the writer; NORMAL sync is durable at commit
// boundaries in WAL mode except for power loss, which we accept.
void PrepareForWriting(Connection& c) {
  if (c.IsReadOnly())  // the access(2) checks should have caught this
    throw StoreError(c.path() + ": SQLite could open the database only read-only. The file was not modified.");
  // Switching a new file to WAL needs an exclusive lock, and SQLite does not
  // wait for it (it skips the busy handler to avoid a deadlock) while another
  // process is creating the same file: retry for up to 30 s.
  for (int attempt = 0;; ++attempt) {
    try {
      c.Exec("PRAGMA journal_mode = WAL");
      break;
    } catch (const StoreError&) {
      if (!c.LastErrorWasBusy() || attempt >= 600) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  c.Exec("PRAGMA synchronous = NORMAL");
  // Take the write lock once and release it without writing: a database that
  // cannot be written (no space for the -wal file, locking refused) fails
  // now, naming the file, not after the first episode has run.
  try {
    Transaction probe(c);
  } catch (const StoreError& e) {
    throw StoreError(std::string(e.what()) + " (cannot take the database's write lock)");
  }
}

}  // namespace

std::unique_ptr<ResultStore> ResultStore::Open(const fs::path& path, Access access) {
  const std::string p = path.string();
  const bool exists = fs::exists(path);
  if (access == Access::kReadOnly && !exists) throw StoreError(p + ": database does not exist");
  if (exists && !fs::is_regular_file(path)) throw StoreError(p + ": expected a database file, found a directory or special file");
  if (exists && !LooksLikeSqlite(path))
    throw StoreError(p + ": expected a TRACER SQLite database, found a file that is not an SQLite database");
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  RefuseWithoutTouching(path);
  if (access == Access::kReadWrite) RefuseUnwritable(path, folder, exists);

  std::unique_ptr<Connection> c = access == Access::kReadOnly
                                      ? OpenReadOnly(path, folder)
                                      : std::make_unique<Connection>(p, Connection::Mode::kReadWriteCreate);
  const SchemaSnapshot seen = Inspect(*c);
  RefuseForeignOrNewer(p, seen);
  c->Exec("PRAGMA foreign_keys = ON");
  const int current = store::CurrentSchemaVersion();
  if (access == Access::kReadWrite) {
    PrepareForWriting(*c);
    if (seen.version < current) Migrate(*c, seen.version);
    SyncDeclaredSchema(*c);
  } else if (seen.version == 0) {
    throw StoreError(p + ": expected a TRACER database, found an empty file");
  } else {
    TempViewsForReading(*c);
  }
  return std::unique_ptr<ResultStore>(new ResultStore(std::move(c), std::max(current, seen.version)));
}

StoreInfo ResultStore::Info() {
  StoreInfo info;
  info.path = c_->path();
  info.schema_version = schema_version_;
  {
    Statement s = c_->Prepare("SELECT journal_mode FROM pragma_journal_mode");
    if (s.Step()) info.journal_mode = s.Text("journal_mode");
  }
  Statement s = c_->Prepare(R"SQL(
    SELECT x.experiment_id AS id, x.name AS name, x.spec_hash AS spec_hash, x.created_utc AS created_utc,
      x.git_commit AS git_commit,
      (SELECT count(*) FROM condition WHERE experiment_id = x.experiment_id) AS conditions,
      (SELECT count(*) FROM context WHERE experiment_id = x.experiment_id) AS contexts,
      (SELECT count(*) FROM episode WHERE experiment_id = x.experiment_id) AS episodes,
      (SELECT count(*) FROM episode WHERE experiment_id = x.experiment_id AND status != 'done') AS failed,
      (SELECT count(*) FROM decision d JOIN episode e USING (episode_id) WHERE e.experiment_id = x.experiment_id)
        AS decisions
    FROM experiment x ORDER BY x.experiment_id)SQL");
  while (s.Step()) {
    info.experiments.push_back({s.Int("id"), s.Text("name"), s.Text("spec_hash"), s.Text("created_utc"),
                                s.Text("git_commit"), s.Int("conditions"), s.Int("contexts"), s.Int("episodes"),
                                s.Int("failed"), s.Int("decisions")});
  }
  return info;
}

std::optional<ExperimentIds> ResultStore::FindExperiment(const std::string& spec_hash) {
  Statement s = c_->Prepare("SELECT experiment_id FROM experiment WHERE spec_hash = ?");
  s.Bind(1, spec_hash);
  if (!s.Step()) return std::nullopt;
  ExperimentIds ids;
  ids.experiment_id = s.Int("experiment_id");
  Statement k = c_->Prepare("SELECT name, condition_id FROM condition WHERE experiment_id = ?");
  k.Bind(1, ids.experiment_id);
  while (k.Step()) ids.condition_id[k.Text("name")] = k.Int("condition_id");
  Statement x = c_->Prepare("SELECT name, context_id FROM context WHERE experiment_id = ?");
  x.Bind(1, ids.experiment_id);
  while (x.Step()) ids.context_id[x.Text("name")] = x.Int("context_id");
  return ids;
}

ExperimentIds ResultStore::InsertExperiment(const ExperimentRecord& e, const std::vector<PluginRecord>& plugins,
                                            const std::vector<ConditionRecord>& conditions,
                                            const std::vector<ContextRecord>& contexts,
                                            const std::vector<ParamRecord>& params,
                                            const std::vector<InputFileRecord>& input_files) {
  Transaction tx(*c_);
  // Another run of the same spec on this database may have stored it since
  // the caller's FindExperiment: under the write lock, reuse its rows.
  {
    Statement s = c_->Prepare("SELECT 1 FROM experiment WHERE spec_hash = ?");
    s.Bind(1, e.spec_hash);
    if (s.Step()) return *FindExperiment(e.spec_hash);  // tx rolls back: nothing written
  }
  ExperimentIds ids;
  {
    Statement s = c_->Prepare(
        "INSERT INTO experiment (name, spec_file, spec_json, spec_hash, overrides_json, seed, git_commit, "
        "tracer_version, constants_json, created_utc, identity_hash, spec_path) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
    s.Bind(1, e.name).Bind(2, e.spec_file).Bind(3, e.spec_json).Bind(4, e.spec_hash).Bind(5, e.overrides_json);
    s.Bind(6, e.seed).Bind(7, e.git_commit).Bind(8, e.tracer_version).Bind(9, e.constants_json);
    s.Bind(10, UtcNowIso8601());
    if (e.identity_hash.empty()) s.BindNull(11);
    else s.Bind(11, e.identity_hash);
    if (e.spec_path.empty()) s.BindNull(12);
    else s.Bind(12, e.spec_path);
    s.Run();
    ids.experiment_id = c_->LastInsertRowId();
  }
  {
    Statement s = c_->Prepare("INSERT INTO input_file (experiment_id, pointer, path, sha256) VALUES (?,?,?,?)");
    for (const InputFileRecord& f : input_files) {
      s.Bind(1, ids.experiment_id).Bind(2, f.pointer).Bind(3, f.path).Bind(4, f.sha256);
      s.Run();
    }
  }
  {
    Statement s = c_->Prepare(
        "INSERT INTO plugin (experiment_id, name, layer, version, build_id, path, sha256) VALUES (?,?,?,?,?,?,?)");
    for (const auto& p : plugins) {
      s.Bind(1, ids.experiment_id).Bind(2, p.name).Bind(3, p.layer).Bind(4, p.version).Bind(5, p.build_id);
      s.Bind(6, p.path).Bind(7, p.sha256);
      s.Run();
    }
  }
  {
    Statement s = c_->Prepare(
        "INSERT INTO condition (experiment_id, name, objective_plugin, interaction_plugin, strategy_plugin, "
        "eta_m, eta_s, eta_e, spec_json, role, theta_bounds_json, execution_plugin) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
    for (const auto& k : conditions) {
      s.Bind(1, ids.experiment_id).Bind(2, k.name).Bind(3, k.objective_plugin).Bind(4, k.interaction_plugin);
      s.Bind(5, k.strategy_plugin).Bind(6, k.eta[0]).Bind(7, k.eta[1]).Bind(8, k.eta[2]).Bind(9, k.spec_json);
      if (k.role.empty()) s.BindNull(10);
      else s.Bind(10, k.role);
      if (k.theta_bounds_json.empty()) s.BindNull(11);
      else s.Bind(11, k.theta_bounds_json);
      if (k.execution_plugin.empty()) s.BindNull(12);
      else s.Bind(12, k.execution_plugin);
      s.Run();
      ids.condition_id[k.name] = c_->LastInsertRowId();
    }
  }
  {
    Statement s = c_->Prepare(
        "INSERT INTO context (experiment_id, name, terrain_type, terrain_seed, friction, payload_kg, spec_json) "
        "VALUES (?,?,?,?,?,?,?)");
    for (const auto& x : contexts) {
      s.Bind(1, ids.experiment_id).Bind(2, x.name).Bind(3, x.terrain_type).Bind(4, x.terrain_seed);
      s.Bind(5, x.friction).Bind(6, x.payload_kg).Bind(7, x.spec_json);
      s.Run();
      ids.context_id[x.name] = c_->LastInsertRowId();
    }
  }
  {
    Statement s =
        c_->Prepare("INSERT INTO param (experiment_id, scope, name, value_json, unit, sha256) VALUES (?,?,?,?,?,?)");
    for (const auto& p : params) {
      s.Bind(1, ids.experiment_id).Bind(2, p.scope).Bind(3, p.name).Bind(4, p.value_json).Bind(5, p.unit);
      if (p.sha256.empty()) s.BindNull(6);
      else s.Bind(6, p.sha256);
      s.Run();
    }
  }
  tx.Commit();
  return ids;
}

std::map<ResultStore::EpisodeKey, EpisodeStatus> ResultStore::StoredEpisodes(std::int64_t experiment_id) {
  std::map<EpisodeKey, EpisodeStatus> out;
  Statement s = c_->Prepare(
      "SELECT condition_id, context_id, repeat_index, status FROM episode WHERE experiment_id = ? ORDER BY episode_id");
  s.Bind(1, experiment_id);
  while (s.Step())
    out[{s.Int("condition_id"), s.Int("context_id"), static_cast<int>(s.Int("repeat_index"))}] =
        ParseEpisodeStatus(s.Text("status"));
  return out;
}

bool ResultStore::HasEpisode(std::int64_t experiment_id, std::int64_t condition_id, std::int64_t context_id,
                             int repeat_index, bool finished_only) {
  Statement s = c_->Prepare(
      std::string("SELECT 1 FROM episode WHERE experiment_id = ? AND condition_id = ? AND context_id = ? AND "
                  "repeat_index = ?") +
      (finished_only ? " AND status = 'done'" : ""));
  s.Bind(1, experiment_id).Bind(2, condition_id).Bind(3, context_id).Bind(4, repeat_index);
  return s.Step();
}

StoredInputs ResultStore::InputsOf(std::int64_t experiment_id) {
  StoredInputs in;
  {
    Statement s = c_->Prepare("SELECT coalesce(identity_hash, '') AS identity_hash FROM experiment WHERE experiment_id = ?");
    s.Bind(1, experiment_id);
    if (s.Step()) in.identity_hash = s.Text("identity_hash");
  }
  {
    Statement s = c_->Prepare("SELECT pointer, path, sha256 FROM input_file WHERE experiment_id = ? ORDER BY rowid");
    s.Bind(1, experiment_id);
    while (s.Step()) in.files.push_back({s.Text("pointer"), s.Text("path"), s.Text("sha256")});
  }
  Statement s = c_->Prepare("SELECT name, sha256 FROM plugin WHERE experiment_id = ?");
  s.Bind(1, experiment_id);
  while (s.Step()) in.plugin_sha256[s.Text("name")] = s.Text("sha256");
  return in;
}

namespace {

// The INSERT of one record table's fields and some keys the record does not
// carry, every value bound by name (":<column>"): the statement and its
// binds both come from the table (core/records/record_fields.h).
template <class Record>
class FieldInsert {
 public:
  FieldInsert(Connection& c, const std::string& table, const std::vector<RecordField<Record>>& fields,
              const std::vector<std::string>& keys)
      : fields_(fields), s_(c.Prepare(Sql(table, fields, keys))) {
    for (const RecordField<Record>& f : fields) index_.push_back(s_.ParameterIndex((":" + f.name).c_str()));
  }
  /// A key's value, kept for every Run until bound again (Run clears the
  /// statement's bindings).
  void Bind(const std::string& key, const FieldValue& v) { keys_[s_.ParameterIndex(key.c_str())] = v; }
  void Run(const Record& r) {
    for (const auto& [i, v] : keys_) BindValue(i, v);
    for (std::size_t i = 0; i < fields_.size(); ++i) BindValue(index_[i], fields_[i].get(r));
    s_.Run();
  }

 private:
  static std::string Sql(const std::string& table, const std::vector<RecordField<Record>>& fields,
                         const std::vector<std::string>& keys) {
    std::string columns, values;
    auto add = [&](const std::string& name) {
      columns += (columns.empty() ? "" : ", ") + name;
      values += (values.empty() ? ":" : ", :") + name;
    };
    for (const std::string& k : keys) add(k);
    for (const RecordField<Record>& f : fields) add(f.name);
    return "INSERT INTO " + table + " (" + columns + ") VALUES (" + values + ")";
  }
  void BindValue(int i, const FieldValue& v) {
    if (const auto* x = std::get_if<std::int64_t>(&v)) s_.Bind(i, *x);
    else if (const auto* d = std::get_if<double>(&v)) s_.Bind(i, *d);
    else if (const auto* t = std::get_if<std::string>(&v)) s_.Bind(i, *t);
    else s_.BindNull(i);
  }

  const std::vector<RecordField<Record>>& fields_;
  Statement s_;
  std::vector<int> index_;
  std::map<int, FieldValue> keys_;
};

}  // namespace

std::int64_t ResultStore::WriteEpisode(const EpisodeRecord& ep, IfStored if_stored) {
  Transaction tx(*c_);
  // Checked under the write lock, so two writers never both store one episode.
  if (if_stored == IfStored::kSkip &&
      HasEpisode(ep.experiment_id, ep.condition_id, ep.context_id, ep.repeat_index))
    return 0;  // tx rolls back: nothing written
  if (if_stored == IfStored::kReplaceUnfinished) {
    if (HasEpisode(ep.experiment_id, ep.condition_id, ep.context_id, ep.repeat_index, /*finished_only=*/true)) return 0;
    // The unfinished episode and (cascade) its decision, solver and metric
    // rows go in the transaction that writes their replacement.
    Statement d = c_->Prepare(
        "DELETE FROM episode WHERE experiment_id = ? AND condition_id = ? AND context_id = ? AND repeat_index = ?");
    d.Bind(1, ep.experiment_id).Bind(2, ep.condition_id).Bind(3, ep.context_id).Bind(4, ep.repeat_index);
    d.Run();
  }
  std::int64_t id = 0;
  {
    FieldInsert<EpisodeRecord> episode(*c_, "episode", EpisodeFields(), {"finished_utc"});
    episode.Bind(":finished_utc", UtcNowIso8601());
    episode.Run(ep);
    id = c_->LastInsertRowId();
  }
  {
    FieldInsert<DecisionRecord> decision(*c_, "decision", DecisionFields(), {"episode_id"});
    FieldInsert<DecisionRecord> response(*c_, "decision_response", DecisionResponseFields(), {"episode_id", "step"});
    decision.Bind(":episode_id", id);
    response.Bind(":episode_id", id);
    for (const DecisionRecord& d : ep.decisions) {
      decision.Run(d);
      response.Bind(":step", std::int64_t{d.step});
      response.Run(d);
    }
  }
  {
    Statement s = c_->Prepare("INSERT INTO decision_signal (episode_id, step, layer, name, value) VALUES (?,?,?,?,?)");
    for (const auto& d : ep.decisions)
      for (const DecisionSignal& x : d.signals) {
        s.Bind(1, id).Bind(2, d.step).Bind(3, x.layer).Bind(4, x.name).Bind(5, x.value);
        s.Run();
      }
  }
  {
    Statement s = c_->Prepare(
        "INSERT INTO solver_stat (episode_id, seq, t_s, status, converged, used_fallback, iterations, solve_time_ms, "
        "cost, constraint_violation) VALUES (?,?,?,?,?,?,?,?,?,?)");
    std::int64_t seq = 0;
    for (const auto& v : ep.solves) {
      s.Bind(1, id).Bind(2, seq++).Bind(3, v.t_s).Bind(4, v.status).Bind(5, v.converged).Bind(6, v.used_fallback);
      s.Bind(7, v.iterations).Bind(8, v.solve_time_ms).Bind(9, v.cost).Bind(10, v.constraint_violation);
      s.Run();
    }
  }
  {
    Statement s = c_->Prepare("INSERT INTO metric (episode_id, name, value, unit) VALUES (?,?,?,?)");
    for (const auto& m : ep.metrics) {
      s.Bind(1, id).Bind(2, m.name).Bind(3, m.value).Bind(4, m.unit);
      s.Run();
    }
  }
  if (commit_observer_.before) commit_observer_.before();
  tx.Commit();
  if (commit_observer_.after) commit_observer_.after();
  return id;
}

MeanAction ResultStore::MeanActionOfFinishedEpisodes(std::int64_t experiment_id) {
  std::string means;
  for (const ThetaComponent& c : kThetaComponents) means += "avg(d." + std::string(c.name) + ") AS " + std::string(c.name) + ", ";
  Statement s = c_->Prepare("SELECT " + means +
                            "count(*) AS n, count(DISTINCT d.episode_id) AS episodes FROM decision d JOIN episode e "
                            "USING (episode_id) WHERE e.experiment_id = ? AND e.status = 'done'");
  s.Bind(1, experiment_id);
  MeanAction m;
  if (!s.Step() || s.Int("n") == 0) return m;
  // avg() of a column that is NULL in every row is NULL: the component stays unset.
  for (const ThetaComponent& c : kThetaComponents) {
    const int col = s.Column(c.name);
    c.set(m.theta, s.ColumnType(col) == Statement::Type::kNull ? std::nullopt : std::optional<double>(s.ColumnDouble(col)));
  }
  m.n_decisions = s.Int("n");
  m.n_episodes = s.Int("episodes");
  return m;
}

std::int64_t ResultStore::FindOrInsertTrainingRun(const std::string& name, const std::string& spec_json,
                                                  const std::string& spec_hash, const std::string& algorithm,
                                                  const std::string& options_json, const std::string& git_commit) {
  {
    Statement s = c_->Prepare("SELECT training_run_id FROM training_run WHERE spec_hash = ?");
    s.Bind(1, spec_hash);
    if (s.Step()) return s.Int("training_run_id");
  }
  Statement s = c_->Prepare(
      "INSERT INTO training_run (name, spec_json, spec_hash, algorithm, options_json, git_commit, created_utc) "
      "VALUES (?,?,?,?,?,?,?)");
  s.Bind(1, name).Bind(2, spec_json).Bind(3, spec_hash).Bind(4, algorithm).Bind(5, options_json).Bind(6, git_commit);
  s.Bind(7, UtcNowIso8601());
  s.Run();
  return c_->LastInsertRowId();
}

void ResultStore::WriteTrainingIteration(std::int64_t run_id, const TrainingIterationRecord& r,
                                         const std::vector<TrainingRolloutRecord>& rollouts) {
  Transaction tx(*c_);
  {
    Statement s = c_->Prepare(
        "INSERT OR REPLACE INTO training_iteration (training_run_id, iteration, mean_return, max_return, min_return, "
        "episodes, falls, failures, step_norm, wall_time_s) VALUES (?,?,?,?,?,?,?,?,?,?)");
    s.Bind(1, run_id).Bind(2, r.iteration).Bind(3, r.mean_return).Bind(4, r.max_return).Bind(5, r.min_return);
    s.Bind(6, r.episodes).Bind(7, r.falls).Bind(8, r.failures).Bind(9, r.step_norm).Bind(10, r.wall_time_s);
    s.Run();
  }
  {
    Statement d = c_->Prepare("DELETE FROM training_rollout WHERE training_run_id = ? AND iteration = ?");
    d.Bind(1, run_id).Bind(2, r.iteration);
    d.Run();
  }
  Statement s = c_->Prepare(
      "INSERT INTO training_rollout (training_run_id, iteration, rollout, direction, sign, context, beta_m, beta_s, "
      "beta_e, seed, status, outcome, episode_return, n_decisions, failure_reason) "
      "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const TrainingRolloutRecord& x : rollouts) {
    s.Bind(1, run_id).Bind(2, r.iteration).Bind(3, x.rollout).Bind(4, x.direction).Bind(5, x.sign).Bind(6, x.context);
    s.Bind(7, x.beta[0]).Bind(8, x.beta[1]).Bind(9, x.beta[2]).Bind(10, x.seed).Bind(11, ToString(x.status));
    s.Bind(12, ToString(x.outcome)).Bind(13, x.episode_return).Bind(14, x.n_decisions);
    if (x.failure_reason.empty()) s.BindNull(15);
    else s.Bind(15, x.failure_reason);
    s.Run();
  }
  tx.Commit();
}

QueryResult ResultStore::Query(const std::string& sql, const std::map<std::string, SqlValue>& params) {
  QueryResult out;
  Statement s = c_->Prepare(sql);
  for (const auto& [name, value] : params) {
    const int i = s.ParameterIndex(name.c_str());
    if (i == 0) continue;
    if (std::holds_alternative<std::int64_t>(value)) s.Bind(i, std::get<std::int64_t>(value));
    else if (std::holds_alternative<double>(value)) s.Bind(i, std::get<double>(value));
    else if (std::holds_alternative<std::string>(value)) s.Bind(i, std::get<std::string>(value));
    else s.BindNull(i);
  }
  for (int i = 0; i < s.ColumnCount(); ++i) out.columns.push_back(s.ColumnName(i));
  while (s.Step()) {
    std::vector<SqlValue> row;
    for (int i = 0; i < s.ColumnCount(); ++i) {
      switch (s.ColumnType(i)) {
        case Statement::Type::kNull: row.emplace_back(std::monostate{}); break;
        case Statement::Type::kInteger: row.emplace_back(s.ColumnInt(i)); break;
        case Statement::Type::kReal: row.emplace_back(s.ColumnDouble(i)); break;
        default: row.emplace_back(s.ColumnText(i)); break;
      }
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace tracer
