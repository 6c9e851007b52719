#pragma once
// A query result's value read leniently, for code below the analysis layer
// (which has analysis::QueryRows): numbers as double or exact integers, NULL
// as NaN, text as text or empty.

#include <limits>
#include <string>
#include <variant>

#include "core/store/result_store.h"

namespace tracer {

/// REAL or INTEGER as a double; NULL or text is NaN.
inline double SqlReal(const SqlValue& v) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::numeric_limits<double>::quiet_NaN();
}

/// INTEGER exactly (seeds use all 63 bits; a double would round them);
/// anything else is 0.
inline std::int64_t SqlInt(const SqlValue& v) {
  const std::int64_t* i = std::get_if<std::int64_t>(&v);
  return i ? *i : 0;
}

/// A stored value as a message shows it: "NULL", "+inf", "-inf", a
/// number in shortest round-trip form, or the text quoted.
std::string DescribeStored(const SqlValue& v);

/// TEXT as a string; anything else is "".
inline std::string SqlText(const SqlValue& v) {
  const std::string* s = std::get_if<std::string>(&v);
  return s ? *s : std::string();
}

}  // namespace tracer
