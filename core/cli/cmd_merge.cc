#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/store/result_store.h"

namespace tracer::cli {

void AddMergeCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("merge", "Merge shard databases of one spec into one database (idempotent)");
  auto out = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  cmd->add_option("OUT", *out, "Merged database (created if absent)")->required();
  cmd->add_option("SHARD", *shards, "Shard databases")->required();
  cmd->callback([&action, out, shards] {
    action = [out, shards]() -> int {
      auto store = ResultStore::Open(*out, ResultStore::Access::kReadWrite);
      std::string hash;
      {
        const QueryResult existing = store->Query("SELECT spec_hash FROM experiment");
        if (existing.rows.size() == 1) hash = std::get<std::string>(existing.rows[0][0]);
      }
      int total = 0;
      for (const std::string& s : *shards) {
        // Shards are merged one at a time: SQLite attaches at most 10 databases.
        const auto [h, added] = store->MergeShard(s, hash);
        hash = h;
        total += added;
        fmt::print("{}: {} episodes added\n", s, added);
      }
      const QueryResult check = store->Query("PRAGMA integrity_check");
      const std::string verdict = std::get<std::string>(check.rows.at(0).at(0));
      fmt::print("{}: {} episodes added from {} shards; integrity {}\n", *out, total, shards->size(), verdict);
      return verdict == "ok" ? 0 : 1;
    };
  });
}

}  // namespace tracer::cli
