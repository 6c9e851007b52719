#pragma once
// The stored records declared once (Drake's named vectors, in our words).
// Each table below lists one SQL table's fields: the column name (also the
// key in the worker codec's JSON), its SQL type, unit, whether it may be
// NULL, its meaning, and how to read and write it on the record. From these
// tables derive the store's INSERT statements and their binds (by name), the
// merge's column lists, the worker codec, the views' column lists and the
// schema documentation test; the store adds a declared column that a
// database lacks when it opens it for writing. The Θ columns come from
// kThetaComponents (core/layers/theta.h), the response columns from
// Response::kNames.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/records/records.h"

namespace tracer {

/// A value as a table holds it: NULL, an integer, a real or text (the same
/// alternatives as a query result's SqlValue).
using FieldValue = std::variant<std::monostate, std::int64_t, double, std::string>;

enum class FieldType { kInteger, kReal, kText };
/// "INTEGER", "REAL", "TEXT".
const char* SqlTypeName(FieldType t);

/// One stored field of a `Record`.
template <class Record>
struct RecordField {
  std::string name;     ///< column name and JSON key
  FieldType type;
  std::string unit;     ///< SI unit ("" when none, "1" dimensionless)
  bool nullable;        ///< NULL allowed (a non-finite real is stored as NULL too)
  std::string meaning;  ///< one line
  std::function<FieldValue(const Record&)> get;
  std::function<void(Record&, const FieldValue&)> set;
};

/// The `decision` table: one row per decision of an episode, keyed by
/// (episode_id, step); episode_id is the store's, so not a field here.
const std::vector<RecordField<DecisionRecord>>& DecisionFields();
/// The `decision_response` table: the Interaction signals of a decision
/// (r_t, r̂_t, the normalised error, z_t, o_t), same key.
const std::vector<RecordField<DecisionRecord>>& DecisionResponseFields();
/// The `episode` table's fields that an episode record carries (the ids,
/// repeat, seed, status, J, counts, wall time); finished_utc is the store's.
const std::vector<RecordField<EpisodeRecord>>& EpisodeFields();

/// The names of `fields`, comma-separated, each prefixed by `prefix`
/// ("d." gives "d.step, d.t_s, ..."): a column list for SQL.
template <class Record>
std::string FieldList(const std::vector<RecordField<Record>>& fields, std::string_view prefix = "") {
  std::string out;
  for (const auto& f : fields) out += (out.empty() ? "" : ", ") + std::string(prefix) + f.name;
  return out;
}

/// A real as a table holds it: NULL when not finite.
FieldValue RealValue(double v);
/// An optional real: NULL when absent or not finite.
FieldValue OptionalRealValue(const std::optional<double>& v);
/// A FieldValue as a double: NaN for NULL or text.
double AsReal(const FieldValue& v);
/// A FieldValue as an optional double: nullopt for NULL.
std::optional<double> AsOptionalReal(const FieldValue& v);
/// A FieldValue as an integer: 0 for anything else.
std::int64_t AsInteger(const FieldValue& v);
/// A FieldValue as text: "" for anything else.
std::string AsText(const FieldValue& v);

}  // namespace tracer
