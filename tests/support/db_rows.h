#pragma once
// Test helper: the rows of a query as text, doubles in hex (%a) so that two
// databases compare equal only when every value is bit-identical.

#include <cstdio>
#include <filesystem>
#include <string>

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
