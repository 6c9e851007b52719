#pragma once
// The result database schema: numbered migrations, applied in order inside
// one transaction each; PRAGMA user_version holds the last one applied.
// docs/schema.md documents every column.

#include <string_view>
#include <vector>

namespace tracer::store {

struct Migration {
  int version;           ///< user_version after this migration
  std::string_view sql;  ///< statements to run
};

/// Every migration, oldest first. Never edit a released one: add a new one.
const std::vector<Migration>& Migrations();

/// The schema version this build writes (the last migration's version).
int CurrentSchemaVersion();

}  // namespace tracer::store
