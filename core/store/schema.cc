#include "core/store/schema.h"

namespace tracer::store {
namespace {

// Schema v1. STRICT tables, CHECK constraints on every enum, foreign keys
// with cascades so that deleting an experiment removes its rows. An episode
// and all its rows are written in one transaction, so a row in `episode`
// means the episode is complete; unfinished episodes leave no trace.
constexpr std::string_view kV1 = R"SQL(
CREATE TABLE experiment (
  experiment_id   INTEGER PRIMARY KEY,
  name            TEXT NOT NULL,
  spec_file       TEXT NOT NULL,
  spec_json       TEXT NOT NULL,
  spec_hash       TEXT NOT NULL UNIQUE CHECK (length(spec_hash) = 64),
  overrides_json  TEXT NOT NULL,
  seed            INTEGER NOT NULL,
  git_commit      TEXT NOT NULL,
  tracer_version  TEXT NOT NULL,
  constants_json  TEXT NOT NULL,
  created_utc     TEXT NOT NULL
) STRICT;

CREATE TABLE plugin (
  plugin_id      INTEGER PRIMARY KEY,
  experiment_id  INTEGER NOT NULL REFERENCES experiment(experiment_id) ON DELETE CASCADE,
  name           TEXT NOT NULL,
  layer          TEXT NOT NULL CHECK (layer IN ('objective', 'interaction', 'strategy', 'execution')),
  version        TEXT NOT NULL,
  build_id       TEXT NOT NULL,
  path           TEXT NOT NULL,
  sha256         TEXT NOT NULL CHECK (length(sha256) = 64),
  UNIQUE (experiment_id, name)
) STRICT;

CREATE TABLE condition (
  condition_id        INTEGER PRIMARY KEY,
  experiment_id       INTEGER NOT NULL REFERENCES experiment(experiment_id) ON DELETE CASCADE,
  name                TEXT NOT NULL,
  objective_plugin    TEXT NOT NULL,
  interaction_plugin  TEXT NOT NULL,
  strategy_plugin     TEXT NOT NULL,
  eta_m               REAL NOT NULL CHECK (eta_m >= 0 AND eta_m <= 1),
  eta_s               REAL NOT NULL CHECK (eta_s >= 0 AND eta_s <= 1),
  eta_e               REAL NOT NULL CHECK (eta_e >= 0 AND eta_e <= 1),
  spec_json           TEXT NOT NULL,
  UNIQUE (experiment_id, name)
) STRICT;

CREATE TABLE context (
  context_id     INTEGER PRIMARY KEY,
  experiment_id  INTEGER NOT NULL REFERENCES experiment(experiment_id) ON DELETE CASCADE,
  name           TEXT NOT NULL,
  terrain_type   TEXT NOT NULL,
  terrain_seed   INTEGER NOT NULL,
  friction       REAL NOT NULL CHECK (friction >= 0),
  payload_kg     REAL NOT NULL CHECK (payload_kg >= 0),
  spec_json      TEXT NOT NULL,
  UNIQUE (experiment_id, name)
) STRICT;

CREATE TABLE param (
  experiment_id  INTEGER NOT NULL REFERENCES experiment(experiment_id) ON DELETE CASCADE,
  scope          TEXT NOT NULL,
  name           TEXT NOT NULL,
  value_json     TEXT NOT NULL,
  unit           TEXT NOT NULL,
  PRIMARY KEY (experiment_id, scope, name)
) STRICT;

CREATE TABLE episode (
  episode_id            INTEGER PRIMARY KEY,
  experiment_id         INTEGER NOT NULL REFERENCES experiment(experiment_id) ON DELETE CASCADE,
  condition_id          INTEGER NOT NULL REFERENCES condition(condition_id) ON DELETE CASCADE,
  context_id            INTEGER NOT NULL REFERENCES context(context_id) ON DELETE CASCADE,
  repeat_index          INTEGER NOT NULL CHECK (repeat_index >= 0),
  seed                  INTEGER NOT NULL,
  status                TEXT NOT NULL CHECK (status IN ('done', 'failed', 'timeout')),
  outcome               TEXT NOT NULL CHECK (outcome IN ('goal', 'fall', 'timeout', 'failed')),
  success               INTEGER NOT NULL CHECK (success IN (0, 1)),
  completion_time_s     REAL,
  roll_rms_rad          REAL,
  pitch_rms_rad         REAL,
  energy_J              REAL,
  n_decisions           INTEGER NOT NULL CHECK (n_decisions >= 0),
  n_solves              INTEGER NOT NULL CHECK (n_solves >= 0),
  n_solve_failures      INTEGER NOT NULL CHECK (n_solve_failures >= 0),
  solve_time_median_ms  REAL,
  failure_reason        TEXT,
  wall_time_s           REAL NOT NULL CHECK (wall_time_s >= 0),
  finished_utc          TEXT NOT NULL,
  UNIQUE (experiment_id, condition_id, context_id, repeat_index)
) STRICT;

CREATE TABLE decision (
  episode_id      INTEGER NOT NULL REFERENCES episode(episode_id) ON DELETE CASCADE,
  step            INTEGER NOT NULL CHECK (step >= 0),
  t_s             REAL NOT NULL,
  beta_m          REAL NOT NULL,
  beta_s          REAL NOT NULL,
  beta_e          REAL NOT NULL,
  v_x_mps         REAL NOT NULL,
  omega_z_radps   REAL NOT NULL,
  body_height_m   REAL NOT NULL,
  swing_height_m  REAL,
  gait_period_s   REAL,
  duty_factor     REAL,
  c_m             REAL NOT NULL,
  c_s             REAL NOT NULL,
  c_e             REAL NOT NULL,
  c_aux           REAL NOT NULL,
  c_posture       REAL NOT NULL,
  c_traction      REAL NOT NULL,
  reward          REAL NOT NULL,
  base_x_m        REAL NOT NULL,
  base_y_m        REAL NOT NULL,
  base_yaw_rad    REAL NOT NULL,
  roll_rad        REAL NOT NULL,
  pitch_rad       REAL NOT NULL,
  goal_distance_m REAL NOT NULL,
  PRIMARY KEY (episode_id, step)
) STRICT, WITHOUT ROWID;

CREATE TABLE solver_stat (
  episode_id            INTEGER NOT NULL REFERENCES episode(episode_id) ON DELETE CASCADE,
  seq                   INTEGER NOT NULL CHECK (seq >= 0),
  t_s                   REAL NOT NULL,
  status                INTEGER NOT NULL,
  converged             INTEGER NOT NULL CHECK (converged IN (0, 1)),
  used_fallback         INTEGER NOT NULL CHECK (used_fallback IN (0, 1)),
  iterations            INTEGER NOT NULL CHECK (iterations >= 0),
  solve_time_ms         REAL NOT NULL,
  cost                  REAL,
  constraint_violation  REAL,
  PRIMARY KEY (episode_id, seq)
) STRICT, WITHOUT ROWID;

CREATE TABLE metric (
  episode_id  INTEGER NOT NULL REFERENCES episode(episode_id) ON DELETE CASCADE,
  name        TEXT NOT NULL,
  value       REAL,
  unit        TEXT NOT NULL,
  PRIMARY KEY (episode_id, name)
) STRICT, WITHOUT ROWID;

CREATE INDEX episode_by_condition ON episode(experiment_id, condition_id);
CREATE INDEX episode_by_context ON episode(experiment_id, context_id);

)SQL";

// Schema v2: the training curve of `tracer train` (docs/training.md).
constexpr std::string_view kV2 = R"SQL(
CREATE TABLE training_run (
  training_run_id  INTEGER PRIMARY KEY,
  name             TEXT NOT NULL,
  spec_json        TEXT NOT NULL,
  spec_hash        TEXT NOT NULL UNIQUE CHECK (length(spec_hash) = 64),
  algorithm        TEXT NOT NULL,
  options_json     TEXT NOT NULL,
  git_commit       TEXT NOT NULL,
  created_utc      TEXT NOT NULL
) STRICT;

CREATE TABLE training_iteration (
  training_run_id  INTEGER NOT NULL REFERENCES training_run(training_run_id) ON DELETE CASCADE,
  iteration        INTEGER NOT NULL CHECK (iteration >= 0),
  mean_return      REAL NOT NULL,
  max_return       REAL NOT NULL,
  min_return       REAL NOT NULL,
  episodes         INTEGER NOT NULL CHECK (episodes >= 0),
  falls            INTEGER NOT NULL CHECK (falls >= 0),
  failures         INTEGER NOT NULL CHECK (failures >= 0),
  step_norm        REAL NOT NULL,
  wall_time_s      REAL NOT NULL CHECK (wall_time_s >= 0),
  PRIMARY KEY (training_run_id, iteration)
) STRICT, WITHOUT ROWID;
)SQL";

// Schema v3: every training rollout with its outcome, so that a failed
// rollout keeps its reason (the curve's `failures` counts them).
constexpr std::string_view kV3 = R"SQL(
CREATE TABLE training_rollout (
  training_run_id  INTEGER NOT NULL REFERENCES training_run(training_run_id) ON DELETE CASCADE,
  iteration        INTEGER NOT NULL CHECK (iteration >= 0),
  rollout          INTEGER NOT NULL CHECK (rollout >= 0),
  direction        INTEGER NOT NULL,
  sign             INTEGER NOT NULL CHECK (sign IN (-1, 1)),
  context          TEXT NOT NULL,
  beta_m           REAL NOT NULL,
  beta_s           REAL NOT NULL,
  beta_e           REAL NOT NULL,
  seed             INTEGER NOT NULL,
  status           TEXT NOT NULL CHECK (status IN ('done', 'failed', 'timeout')),
  outcome          TEXT NOT NULL CHECK (outcome IN ('goal', 'fall', 'timeout', 'failed')),
  episode_return   REAL NOT NULL,
  n_decisions      INTEGER NOT NULL CHECK (n_decisions >= 0),
  failure_reason   TEXT,
  PRIMARY KEY (training_run_id, iteration, rollout)
) STRICT, WITHOUT ROWID;
)SQL";

// Schema v4: outcomes that see Stability (attitude RMS, slip distance).
constexpr std::string_view kV4 = R"SQL(
ALTER TABLE episode ADD COLUMN attitude_rms_rad REAL;
ALTER TABLE episode ADD COLUMN slip_m REAL;

)SQL";

// Schema v5: an experiment's identity by content — the hash of its spec
// text, every file it reads and every plugin — and the files themselves, so
// that --resume can refuse inputs that changed.
constexpr std::string_view kV5 = R"SQL(
ALTER TABLE experiment ADD COLUMN identity_hash TEXT CHECK (identity_hash IS NULL OR length(identity_hash) = 64);

CREATE TABLE input_file (
  experiment_id  INTEGER NOT NULL REFERENCES experiment(experiment_id) ON DELETE CASCADE,
  pointer        TEXT NOT NULL,
  path           TEXT NOT NULL,
  sha256         TEXT NOT NULL CHECK (length(sha256) = 64),
  PRIMARY KEY (experiment_id, pointer)
) STRICT;
)SQL";

// Schema v6: the Interaction layer's signals per decision (docs/interaction.md):
// the realised response r_t, the prediction r̂_t when the layer predicts,
// the normalised prediction error and z_t. A table of its own, one row per
// decision row, so the decision table and every earlier database stay as
// they were. o_json is the observation o_t the layers saw (what fitting an
// Interaction model needs besides Θ and r): {"goal_B_m": [x, y],
// "goal_distance_m", "v_B_mps": [3], "w_B_radps": [3], "roll_rad",
// "pitch_rad", "base_height_m", "height_scan_m": [9]}.
constexpr std::string_view kV6 = R"SQL(
CREATE TABLE decision_response (
  episode_id           INTEGER NOT NULL,
  step                 INTEGER NOT NULL,
  r_v_forward_mps      REAL NOT NULL,
  r_yaw_rate_radps     REAL NOT NULL,
  r_height_m           REAL NOT NULL,
  r_slip_mps           REAL NOT NULL CHECK (r_slip_mps >= 0),
  r_power_W            REAL NOT NULL CHECK (r_power_W >= 0),
  r_sinkage_m          REAL NOT NULL CHECK (r_sinkage_m >= 0),
  rhat_v_forward_mps   REAL,
  rhat_yaw_rate_radps  REAL,
  rhat_height_m        REAL,
  rhat_slip_mps        REAL,
  rhat_power_W         REAL,
  rhat_sinkage_m       REAL,
  response_error       REAL CHECK (response_error IS NULL OR response_error >= 0),
  z_json               TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(z_json)),
  o_json               TEXT NOT NULL CHECK (json_valid(o_json)),
  PRIMARY KEY (episode_id, step),
  FOREIGN KEY (episode_id, step) REFERENCES decision(episode_id, step) ON DELETE CASCADE
) STRICT, WITHOUT ROWID;

)SQL";

// Schema v7: named per-decision signals the layers emit (Layer::EmitSignal,
// docs/writing_a_plugin.md "Signals"), long format, one row per (decision,
// layer, name), written in the episode's transaction.
constexpr std::string_view kV7 = R"SQL(
CREATE TABLE decision_signal (
  episode_id  INTEGER NOT NULL,
  step        INTEGER NOT NULL,
  layer       TEXT NOT NULL CHECK (layer IN ('objective', 'interaction', 'strategy', 'execution')),
  name        TEXT NOT NULL,
  value       REAL NOT NULL,
  PRIMARY KEY (episode_id, step, layer, name),
  FOREIGN KEY (episode_id, step) REFERENCES decision(episode_id, step) ON DELETE CASCADE
) STRICT, WITHOUT ROWID;

)SQL";

// Schema v8: what a reader of the database needs to find and trust the
// inputs again. experiment.spec_path: the spec's absolute path, so a replay
// started in another folder finds it (spec_file stays as given).
// param.sha256: for a parameter naming a file, the SHA-256 of that file's
// contents beside the path and the values read from it.
constexpr std::string_view kV8 = R"SQL(
ALTER TABLE experiment ADD COLUMN spec_path TEXT;
ALTER TABLE param ADD COLUMN sha256 TEXT CHECK (sha256 IS NULL OR length(sha256) = 64);
)SQL";

// Schema v9: what a condition stands for (core/records/role.h), so that
// reports find conditions by role whatever they are named, and the bounds
// its Strategy commands Θ within, so that analysis normalises Θ by them.
constexpr std::string_view kV9 = R"SQL(
ALTER TABLE condition ADD COLUMN role TEXT CHECK (role IS NULL OR role IN
  ('fixed', 'balanced', 'anchor:motion', 'anchor:stability', 'anchor:energy'));
ALTER TABLE condition ADD COLUMN theta_bounds_json TEXT CHECK (theta_bounds_json IS NULL OR json_valid(theta_bounds_json));
CREATE UNIQUE INDEX condition_role ON condition(experiment_id, role) WHERE role IS NOT NULL;
)SQL";

// Schema v10: the Execution a condition runs (a condition may name its own
// beside the experiment's), so that Executions are compared and swapped
// inside one experiment. NULL in rows written before: the experiment's.
constexpr std::string_view kV10 = R"SQL(
ALTER TABLE condition ADD COLUMN execution_plugin TEXT;
)SQL";

}  // namespace

const std::vector<Migration>& Migrations() {
  static const std::vector<Migration> kAll = {{1, kV1}, {2, kV2}, {3, kV3}, {4, kV4}, {5, kV5},
                                              {6, kV6}, {7, kV7}, {8, kV8}, {9, kV9}, {10, kV10}};
  return kAll;
}

int CurrentSchemaVersion() { return Migrations().back().version; }

}  // namespace tracer::store
