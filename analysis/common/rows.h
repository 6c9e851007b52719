#pragma once
// Reading a query result by column name. Every analysis query lives in
// analysis/*/sql/; the C++ side names the columns it reads, so reordering a
// SELECT list cannot silently shift values, and a column the SQL does not
// have is an error that names it.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/store/result_store.h"

namespace tracer::analysis {

/// A REAL, INTEGER or NULL value as a double: NULL (how the store keeps a
/// NaN or infinity) is NaN. Text is an InvariantError.
double AsDouble(const SqlValue& v);

/// The rows of one query, read by column name. The column indices are found
/// once, when the result is wrapped.
class QueryRows {
 public:
  explicit QueryRows(QueryResult result);

  class Row {
   public:
    /// REAL or INTEGER; NULL is NaN (see AsDouble).
    double Double(std::string_view column) const;
    /// INTEGER; NULL or any other type is an InvariantError.
    std::int64_t Int(std::string_view column) const;
    /// INTEGER, or nothing for NULL.
    std::optional<std::int64_t> OptInt(std::string_view column) const;
    /// TEXT; NULL or any other type is an InvariantError.
    std::string Text(std::string_view column) const;
    /// TEXT, or nothing for NULL.
    std::optional<std::string> OptText(std::string_view column) const;
    bool IsNull(std::string_view column) const;

   private:
    friend class QueryRows;
    Row(const QueryRows& owner, std::size_t index) : owner_(&owner), index_(index) {}
    const SqlValue& Get(std::string_view column) const;
    const QueryRows* owner_;
    std::size_t index_;
  };

  std::size_t size() const { return result_.rows.size(); }
  bool empty() const { return result_.rows.empty(); }
  Row operator[](std::size_t i) const { return Row(*this, i); }
  /// True when the query has a column of that name.
  bool HasColumn(std::string_view column) const;

  class Iterator {
   public:
    Iterator(const QueryRows& owner, std::size_t i) : owner_(&owner), i_(i) {}
    Row operator*() const { return (*owner_)[i_]; }
    Iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator!=(const Iterator& o) const { return i_ != o.i_; }

   private:
    const QueryRows* owner_;
    std::size_t i_;
  };
  Iterator begin() const { return Iterator(*this, 0); }
  Iterator end() const { return Iterator(*this, size()); }

 private:
  std::size_t Index(std::string_view column) const;
  std::string ColumnList() const;
  QueryResult result_;
  std::map<std::string, std::size_t, std::less<>> index_;
};

/// Runs `sql` (one of the embedded analysis/*/sql/ files) on the store and
/// wraps the result.
QueryRows RunQuery(ResultStore& store, std::string_view sql, const std::map<std::string, SqlValue>& params = {});

}  // namespace tracer::analysis
