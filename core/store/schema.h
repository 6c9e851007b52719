#pragma once
// The result database schema: numbered migrations of the tables, applied in
// order inside one transaction each (PRAGMA user_version holds the last one
// applied); the views, each defined once in its current form and
// re-created after migrating; and the columns the record tables declare
// (core/records/record_fields.h), added to a database that lacks one.
// docs/schema.md documents every column.

#include <string>
#include <string_view>
#include <vector>

namespace tracer::store {

struct Migration {
  int version;           ///< user_version after this migration
  std::string_view sql;  ///< statements to run
};

/// Every migration, oldest first: tables and indexes only. Never change what
/// a released one does to the tables: add a new one.
const std::vector<Migration>& Migrations();

/// The schema version this build writes (the last migration's version).
int CurrentSchemaVersion();

struct ViewDefinition {
  std::string name;
  std::string sql;  ///< the CREATE VIEW statement, as SQLite keeps it in sqlite_schema
};
/// Every view in its current definition.
const std::vector<ViewDefinition>& CurrentViews();

/// A column a record table declares (core/records/record_fields.h).
struct DeclaredColumn {
  std::string table, name, sql_type;
};
/// Every declared column of episode, decision and decision_response.
const std::vector<DeclaredColumn>& DeclaredColumns();

}  // namespace tracer::store
