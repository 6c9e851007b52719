#include "core/records/record_codec.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/common/check.h"
#include "core/records/record_fields.h"

namespace tracer {

using nlohmann::json;

namespace {

// JSON has no NaN/inf; the store writes them as NULL, so null round-trips.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double Get(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

json ToJson(const FieldValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return nullptr;
}

FieldValue FromJson(const json& j, FieldType type) {
  if (j.is_null()) return {};
  switch (type) {
    case FieldType::kInteger: return j.get<std::int64_t>();
    case FieldType::kReal: return j.get<double>();
    case FieldType::kText: return j.get<std::string>();
  }
  return {};
}

// Every field of `fields` of `record`, keyed by its column name.
template <class Record>
void Encode(const std::vector<RecordField<Record>>& fields, const Record& record, json& out) {
  for (const RecordField<Record>& f : fields) out[f.name] = ToJson(f.get(record));
}

template <class Record>
void Decode(const std::vector<RecordField<Record>>& fields, const json& in, Record& record) {
  for (const RecordField<Record>& f : fields) {
    TRACER_CHECK_MSG(in.contains(f.name), "worker record without '" << f.name << "'");
    f.set(record, FromJson(in.at(f.name), f.type));
  }
}

}  // namespace

std::string EncodeEpisode(const EpisodeRecord& r) {
  json j = json::object();
  Encode(EpisodeFields(), r, j);
  json& d = j["decisions"] = json::array();
  for (const DecisionRecord& x : r.decisions) {
    json row = json::object();
    Encode(DecisionFields(), x, row);
    Encode(DecisionResponseFields(), x, row);
    // Not stored, but needed by whoever reads the record in the parent:
    // the prediction's σ and the layers' signals.
    if (x.prediction) {
      json sigma = json::array();
      for (double s : x.prediction->sigma) sigma.push_back(Num(s));
      row["sigma"] = sigma;
    }
    json signals = json::array();
    for (const DecisionSignal& s : x.signals) signals.push_back({s.layer, s.name, s.value});
    row["signals"] = signals;
    d.push_back(std::move(row));
  }
  json& s = j["solves"] = json::array();
  for (const SolveRecord& v : r.solves)
    s.push_back({Num(v.t_s), v.status, v.converged, v.used_fallback, v.iterations, Num(v.solve_time_ms), Num(v.cost),
                 Num(v.constraint_violation)});
  json& m = j["metrics"] = json::array();
  for (const MetricRecord& x : r.metrics) m.push_back({x.name, Num(x.value), x.unit});
  return j.dump();
}

EpisodeRecord DecodeEpisode(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  TRACER_CHECK_MSG(!j.is_discarded() && j.is_object(), "worker sent a malformed episode record");
  EpisodeRecord r;
  Decode(EpisodeFields(), j, r);
  for (const json& x : j.at("decisions")) {
    DecisionRecord d;
    Decode(DecisionFields(), x, d);
    Decode(DecisionResponseFields(), x, d);
    if (x.contains("sigma")) {
      if (!d.prediction) d.prediction = ResponsePrediction{};
      for (std::size_t i = 0; i < Response::kSize; ++i) d.prediction->sigma[i] = Get(x["sigma"].at(i));
    }
    for (const json& s : x.at("signals"))
      d.signals.push_back({s[0].get<std::string>(), s[1].get<std::string>(), Get(s[2])});
    r.decisions.push_back(std::move(d));
  }
  for (const json& x : j.at("solves"))
    r.solves.push_back(SolveRecord{Get(x[0]), x[1].get<int>(), x[2].get<bool>(), x[3].get<bool>(), x[4].get<int>(),
                                   Get(x[5]), Get(x[6]), Get(x[7])});
  for (const json& x : j.at("metrics")) r.metrics.push_back({x[0].get<std::string>(), Get(x[1]), x[2].get<std::string>()});
  return r;
}

}  // namespace tracer
