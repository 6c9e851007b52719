#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/store/result_store.h"

namespace tracer::cli {

namespace {

// The merged database's integrity check, printed; 0 when it passes.
int ReportMerged(ResultStore& store, const std::string& out, int added, std::size_t shards) {
  const QueryResult check = store.Query("PRAGMA integrity_check");
  const std::string verdict = std::get<std::string>(check.rows.at(0).at(0));
  fmt::print("{}: {} episodes added from {} shards; integrity {}\n", out, added, shards, verdict);
  return verdict == "ok" ? 0 : 1;
}

}  // namespace

void AddMergeCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("merge", "Merge shard databases of one spec into one database (idempotent)");
  auto out = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  cmd->add_option("OUT", *out, "Merged database (created if absent)")->required();
  cmd->add_option("SHARD", *shards, "Shard databases")->required();
  auto several = std::make_shared<bool>(false);
  cmd->add_flag("--several-experiments", *several,
                "Shards holding several experiments each (the counterfactual shards of `tracer diagnose "
                "--task-index`): every experiment is merged");
  cmd->callback([&action, out, shards, several] {
    action = [out, shards, several]() -> int {
      auto store = ResultStore::Open(*out, ResultStore::Access::kReadWrite);
      if (*several) {
        int total = 0;
        for (const std::string& s : *shards) {
          const int added = store->MergeShardExperiments(s);
          total += added;
          fmt::print("{}: {} episodes added\n", s, added);
        }
        return ReportMerged(*store, *out, total, shards->size());
      }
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
      return ReportMerged(*store, *out, total, shards->size());
    };
  });
}

}  // namespace tracer::cli
