#pragma once
// Thin RAII wrappers over the SQLite C API. Internal to core/store: the only
// code in the project that includes sqlite3.h.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace tracer::store {

/// One prepared statement. Bind indices are 1-based, as in SQLite.
class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& o) noexcept;

  Statement& Bind(int i, double v);        ///< NaN/inf bind as NULL
  Statement& Bind(int i, std::int64_t v);
  Statement& Bind(int i, int v) { return Bind(i, static_cast<std::int64_t>(v)); }
  Statement& Bind(int i, bool v) { return Bind(i, static_cast<std::int64_t>(v ? 1 : 0)); }
  Statement& Bind(int i, std::string_view v);
  Statement& Bind(int i, const char* v) { return Bind(i, std::string_view(v)); }
  Statement& Bind(int i, const std::string& v) { return Bind(i, std::string_view(v)); }
  Statement& Bind(int i, const std::optional<double>& v);
  Statement& BindNull(int i);
  /// Index of a named parameter (":name"), 0 when the statement has none.
  int ParameterIndex(const char* name) const;

  /// Steps once; true when a row is available. Throws StoreError on error.
  bool Step();
  /// Steps to completion (for statements returning no rows) and resets.
  void Run();
  void Reset();

  enum class Type { kNull, kInteger, kReal, kText, kBlob };
  Type ColumnType(int col) const;
  double ColumnDouble(int col) const;
  std::int64_t ColumnInt(int col) const;
  std::string ColumnText(int col) const;
  int ColumnCount() const;
  std::string ColumnName(int col) const;

  /// Values of the current row by column name (as named by the SELECT), so
  /// a decoder never depends on column order. Throws StoreError naming the
  /// column when the statement has no column of that name.
  std::int64_t Int(std::string_view column) const { return ColumnInt(Column(column)); }
  double Double(std::string_view column) const { return ColumnDouble(Column(column)); }
  std::string Text(std::string_view column) const { return ColumnText(Column(column)); }
  int Column(std::string_view column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// An open connection.
class Connection {
 public:
  /// kReadOnlyImmutable opens with SQLite's `immutable=1` URI parameter: no
  /// locks, no -shm/-wal files. Only honest for a file nobody can change
  /// (read-only media); ResultStore::Open uses it only there.
  enum class Mode { kReadOnly, kReadOnlyImmutable, kReadWrite, kReadWriteCreate };
  Connection(const std::string& path, Mode mode);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  void Exec(std::string_view sql);
  Statement Prepare(std::string_view sql) { return Statement(db_, sql); }
  std::int64_t QueryInt(std::string_view sql);
  std::int64_t LastInsertRowId() const;
  const std::string& path() const { return path_; }
  sqlite3* raw() { return db_; }
  /// True when SQLite opened the file read-only although writing was asked
  /// for (SQLite falls back silently when the OS refuses write access).
  bool IsReadOnly() const;
  /// True when the last failed call failed because another connection held
  /// a lock SQLite would not wait for (SQLITE_BUSY).
  bool LastErrorWasBusy() const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

/// BEGIN IMMEDIATE ... COMMIT, rolled back when destroyed uncommitted.
class Transaction {
 public:
  explicit Transaction(Connection& c);
  ~Transaction();
  void Commit();

 private:
  Connection& c_;
  bool done_ = false;
};

}  // namespace tracer::store
