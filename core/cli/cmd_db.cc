#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/store/result_store.h"

namespace tracer::cli {

void AddDbCommand(CLI::App& app, Action& action) {
  auto* db = app.add_subcommand("db", "Inspect a result database");
  db->require_subcommand(1);
  auto* info = db->add_subcommand("info", "Schema version, experiments and row counts of a database");
  auto path = std::make_shared<std::string>();
  info->add_option("DB", *path, "Result database (SQLite)")->required();
  info->callback([&action, path] {
    action = [path]() -> int {
      auto store = ResultStore::Open(*path, ResultStore::Access::kReadOnly);
      const StoreInfo i = store->Info();
      fmt::print("database:       {}\nschema version: {}\njournal mode:   {}\nexperiments:    {}\n", i.path,
                 i.schema_version, i.journal_mode, i.experiments.size());
      for (const auto& e : i.experiments) {
        fmt::print("  [{}] {}  spec {}  created {}  commit {}\n", e.id, e.name, e.spec_hash.substr(0, 12),
                   e.created_utc, e.git_commit);
        fmt::print("      {} conditions, {} contexts, {} episodes ({} not done), {} decisions\n", e.conditions,
                   e.contexts, e.episodes, e.episodes_failed, e.decisions);
      }
      return 0;
    };
  });
}

}  // namespace tracer::cli
