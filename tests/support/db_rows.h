#pragma once
// Test helper: the rows of a query as text, doubles in hex (%a) so that two
// databases compare equal only when every value is bit-identical.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/store/result_store.h"

namespace tracer::testing {

inline std::string DumpRows(const std::filesystem::path& db, const std::string& sql) {
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  std::string out;
  for (const auto& row : store->Query(sql).rows) {
    for (const auto& v : row) {
      if (std::holds_alternative<std::int64_t>(v)) {
        out += std::to_string(std::get<std::int64_t>(v));
      } else if (std::holds_alternative<double>(v)) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%a", std::get<double>(v));
        out += buf;
      } else if (std::holds_alternative<std::string>(v)) {
        out += std::get<std::string>(v);
      } else {
        out += "NULL";
      }
      out += "|";
    }
    out += "\n";
  }
  return out;
}

/// v_episode without wall_time_s (the one column that is not deterministic).
inline constexpr const char* kEpisodeRowsSql =
    "SELECT episode_id, experiment, condition, context, context_seed, repeat_index, status, outcome, "
    "completion_time_s, roll_rms_rad, pitch_rms_rad, energy_J, n_decisions FROM v_episode ORDER BY episode_id";
inline constexpr const char* kDecisionRowsSql = "SELECT * FROM v_decision ORDER BY episode_id, step";

}  // namespace tracer::testing

namespace tracer::testing {

/// Columns whose values are clock readings: everything else in a result
/// database is a deterministic function of the spec and its seeds.
inline bool IsWallClockColumn(const std::string& c) {
  return c == "wall_time_s" || c == "finished_utc" || c == "created_utc" || c == "solve_time_ms" ||
         c == "solve_time_median_ms";
}

/// The columns of `table` in `db`, in schema order.
inline std::vector<std::string> TableColumns(const std::filesystem::path& db, const std::string& table) {
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  std::vector<std::string> out;
  for (const auto& row : store->Query("SELECT name FROM pragma_table_info('" + table + "')").rows)
    out.push_back(std::get<std::string>(row[0]));
  return out;
}

/// Every row of `table` over `columns` (wall-clock columns dropped), in
/// primary-key order, as text with doubles in hex.
inline std::string DumpTable(const std::filesystem::path& db, const std::string& table,
                             const std::vector<std::string>& columns) {
  std::string list;
  for (const std::string& c : columns)
    if (!IsWallClockColumn(c)) list += (list.empty() ? "" : ", ") + c;
  return DumpRows(db, "SELECT " + list + " FROM " + table + " ORDER BY " + list);
}

/// DumpTable over every column of the table.
inline std::string DumpTable(const std::filesystem::path& db, const std::string& table) {
  return DumpTable(db, table, TableColumns(db, table));
}

/// The tables that hold an experiment's results.
inline const std::vector<std::string>& ResultTables() {
  static const std::vector<std::string> kTables = {"episode", "decision", "decision_response", "solver_stat",
                                                    "metric"};
  return kTables;
}

}  // namespace tracer::testing
