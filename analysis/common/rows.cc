#include "analysis/common/rows.h"

#include <cmath>
#include <limits>

#include "core/common/check.h"

namespace tracer::analysis {

namespace {

const char* TypeName(const SqlValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "NULL";
  if (std::holds_alternative<std::int64_t>(v)) return "INTEGER";
  if (std::holds_alternative<double>(v)) return "REAL";
  return "TEXT";
}

// The value as T, nothing for NULL; another type is an InvariantError.
template <class T>
std::optional<T> Typed(const SqlValue& v, std::string_view column, const char* want) {
  if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
  TRACER_CHECK_MSG(std::holds_alternative<T>(v),
                   "column '" << column << "': expected " << want << ", found " << TypeName(v));
  return std::get<T>(v);
}

template <class T>
T Required(std::optional<T> v, std::string_view column, const char* want) {
  TRACER_CHECK_MSG(v.has_value(), "column '" << column << "': expected " << want << ", found NULL");
  return std::move(*v);
}

}  // namespace

double AsDouble(const SqlValue& v) {
  if (std::holds_alternative<double>(v)) return std::get<double>(v);
  if (std::holds_alternative<std::int64_t>(v)) return static_cast<double>(std::get<std::int64_t>(v));
  TRACER_CHECK_MSG(std::holds_alternative<std::monostate>(v), "expected a number, found TEXT");
  return std::numeric_limits<double>::quiet_NaN();
}

QueryRows::QueryRows(QueryResult result) : result_(std::move(result)) {
  for (std::size_t i = 0; i < result_.columns.size(); ++i) index_.emplace(result_.columns[i], i);
}

bool QueryRows::HasColumn(std::string_view column) const { return index_.find(column) != index_.end(); }

std::size_t QueryRows::Index(std::string_view column) const {
  const auto it = index_.find(column);
  TRACER_CHECK_MSG(it != index_.end(), "query has no column '" << column << "' (columns: " << ColumnList() << ")");
  return it->second;
}

std::string QueryRows::ColumnList() const {
  std::string have;
  for (const std::string& c : result_.columns) have += (have.empty() ? "" : ", ") + c;
  return have;
}

const SqlValue& QueryRows::Row::Get(std::string_view column) const {
  return owner_->result_.rows[index_][owner_->Index(column)];
}

double QueryRows::Row::Double(std::string_view column) const { return AsDouble(Get(column)); }

std::optional<std::int64_t> QueryRows::Row::OptInt(std::string_view column) const {
  return Typed<std::int64_t>(Get(column), column, "INTEGER");
}

std::int64_t QueryRows::Row::Int(std::string_view column) const {
  return Required(OptInt(column), column, "INTEGER");
}

std::optional<std::string> QueryRows::Row::OptText(std::string_view column) const {
  return Typed<std::string>(Get(column), column, "TEXT");
}

std::string QueryRows::Row::Text(std::string_view column) const { return Required(OptText(column), column, "TEXT"); }

bool QueryRows::Row::IsNull(std::string_view column) const {
  return std::holds_alternative<std::monostate>(Get(column));
}

QueryRows RunQuery(ResultStore& store, std::string_view sql, const std::map<std::string, SqlValue>& params) {
  return QueryRows(store.Query(std::string(sql), params));
}

}  // namespace tracer::analysis
