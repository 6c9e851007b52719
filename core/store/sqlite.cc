#include "core/store/sqlite.h"

#include <sqlite3.h>

#include <cmath>
#include <cstdio>

#include "core/common/error.h"

namespace tracer::store {

namespace {
[[noreturn]] void Fail(sqlite3* db, const std::string& what) {
  std::string msg = what;
  if (db != nullptr) {
    msg += ": ";
    msg += sqlite3_errmsg(db);
    const char* file = sqlite3_db_filename(db, "main");
    if (file != nullptr && file[0] != '\0') msg = std::string(file) + ": " + msg;
  }
  throw StoreError(msg);
}
}  // namespace

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK)
    Fail(db, "cannot prepare statement '" + std::string(sql.substr(0, 80)) + "'");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement::Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }

Statement& Statement::Bind(int i, double v) {
  if (!std::isfinite(v)) return BindNull(i);
  if (sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) Fail(db_, "bind");
  return *this;
}
Statement& Statement::Bind(int i, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) Fail(db_, "bind");
  return *this;
}
Statement& Statement::Bind(int i, std::string_view v) {
  if (sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    Fail(db_, "bind");
  return *this;
}
Statement& Statement::Bind(int i, const std::optional<double>& v) { return v ? Bind(i, *v) : BindNull(i); }
Statement& Statement::BindNull(int i) {
  if (sqlite3_bind_null(stmt_, i) != SQLITE_OK) Fail(db_, "bind");
  return *this;
}

int Statement::ParameterIndex(const char* name) const { return sqlite3_bind_parameter_index(stmt_, name); }

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Fail(db_, "step");
}

void Statement::Run() {
  while (Step()) {
  }
  Reset();
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

Statement::Type Statement::ColumnType(int col) const {
  switch (sqlite3_column_type(stmt_, col)) {
    case SQLITE_NULL: return Type::kNull;
    case SQLITE_INTEGER: return Type::kInteger;
    case SQLITE_FLOAT: return Type::kReal;
    case SQLITE_BLOB: return Type::kBlob;
    default: return Type::kText;
  }
}

double Statement::ColumnDouble(int col) const { return sqlite3_column_double(stmt_, col); }
std::int64_t Statement::ColumnInt(int col) const { return sqlite3_column_int64(stmt_, col); }
std::string Statement::ColumnText(int col) const {
  const unsigned char* t = sqlite3_column_text(stmt_, col);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string();
}
int Statement::ColumnCount() const { return sqlite3_column_count(stmt_); }
std::string Statement::ColumnName(int col) const { return sqlite3_column_name(stmt_, col); }

int Statement::Column(std::string_view column) const {
  const int n = ColumnCount();
  for (int i = 0; i < n; ++i)
    if (column == sqlite3_column_name(stmt_, i)) return i;
  throw StoreError("query has no column '" + std::string(column) + "' (in '" +
                   std::string(sqlite3_sql(stmt_)).substr(0, 80) + "')");
}

namespace {
// "file:" URI of a path (RFC 3986 escaping of the characters SQLite treats specially).
std::string FileUri(const std::string& path) {
  std::string uri = "file:";
  for (const char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c >= 0x7f) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      uri += buf;
    } else {
      uri += ch;
    }
  }
  return uri;
}
}  // namespace

Connection::Connection(const std::string& path, Mode mode) : path_(path) {
  int flags = SQLITE_OPEN_NOMUTEX;
  std::string name = path;
  switch (mode) {
    case Mode::kReadOnly: flags |= SQLITE_OPEN_READONLY; break;
    case Mode::kReadOnlyImmutable:
      flags |= SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
      name = FileUri(path) + "?immutable=1";
      break;
    case Mode::kReadWrite: flags |= SQLITE_OPEN_READWRITE; break;
    case Mode::kReadWriteCreate: flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE; break;
  }
  if (sqlite3_open_v2(name.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    std::string msg = path + ": cannot open database: " + (db_ ? sqlite3_errmsg(db_) : "out of memory");
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(msg);
  }
  sqlite3_extended_result_codes(db_, 1);
  // Another writer (a second run on the same file) waits instead of failing.
  sqlite3_busy_timeout(db_, 30000);
}

Connection::~Connection() { sqlite3_close(db_); }

bool Connection::IsReadOnly() const { return sqlite3_db_readonly(db_, "main") == 1; }
bool Connection::LastErrorWasBusy() const { return (sqlite3_extended_errcode(db_) & 0xff) == SQLITE_BUSY; }

void Connection::Exec(std::string_view sql) {
  char* err = nullptr;
  const std::string s(sql);
  if (sqlite3_exec(db_, s.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = path_ + ": " + (err ? err : "error") + " (in '" + s.substr(0, 80) + "')";
    sqlite3_free(err);
    throw StoreError(msg);
  }
}

std::int64_t Connection::QueryInt(std::string_view sql) {
  Statement s(db_, sql);
  if (!s.Step()) Fail(db_, "query returned no row");
  return s.ColumnInt(0);
}

std::int64_t Connection::LastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }

Transaction::Transaction(Connection& c) : c_(c) { c_.Exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_) {
    try {
      c_.Exec("ROLLBACK");
    } catch (...) {
      // Nothing to do: a failed rollback leaves SQLite to roll back on close.
    }
  }
}

void Transaction::Commit() {
  c_.Exec("COMMIT");
  done_ = true;
}

}  // namespace tracer::store
