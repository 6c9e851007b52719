#pragma once
// The decisions of stored sweeps as an Interaction model's data: per
// decision o_t, Θ_t and r_t, and the history H_t the episode loop held at
// that decision, rebuilt from the episode's earlier rows exactly as the
// loop builds it (core/trial/episode.cc).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/layers/messages.h"

namespace tracer {

struct ResponseSampleRow {
  std::int64_t episode_id = 0;
  int step = 0;
  std::string context;
  Observation observation;
  StrategyAction theta;
  Response response;
  std::vector<double> stored_z;  ///< z_json of the row (empty when the run had no z)
  /// The context's true properties (PrivilegedFeatures of its stored spec):
  /// what the privileged baseline is given and no other model sees.
  std::vector<double> privileged;
};

/// One episode's rows in step order.
struct ResponseEpisode {
  std::vector<ResponseSampleRow> rows;
  /// H_t for row `i` with the last `intervals` (Θ, r) pairs (all when
  /// intervals ≥ i): observations o_{t-K..t}, actions and responses before t.
  InteractionHistory HistoryAt(std::size_t i, int intervals) const;
};

struct ResponseDataset {
  std::filesystem::path db;
  std::string experiment;        ///< name of the experiment read
  std::string identity_hash;     ///< its identity (spec, inputs, plugins)
  std::vector<ResponseEpisode> episodes;
  std::size_t rows() const;
};

/// Every decision of every episode of the database's experiment (there must
/// be exactly one; `experiment` picks one by name when there are several).
/// Throws InputError naming the file when it holds none or no responses.
ResponseDataset LoadResponseDataset(const std::filesystem::path& db, const std::string& experiment = "");

}  // namespace tracer
