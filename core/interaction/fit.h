#pragma once
// `tracer fit interaction FIT_SPEC`: fits the Interaction model on a
// training database, chooses the model class and hyper-parameters by the
// mean normalised prediction error on a validation database, and writes the
// chosen model with its provenance (docs/interaction.md).

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/json_file.h"
#include "core/fit/fit_spec.h"
#include "core/interaction/dataset.h"
#include "core/interaction/response_model.h"

namespace tracer {

/// One candidate of the search.
struct ResponseModelChoice {
  std::string model_class = "linear";
  int history_intervals = 5;
  double ridge_lambda = 1.0;
};

/// Ridge fit of `choice` on `train` (deterministic: no randomness). With
/// `scale`, the responses are standardised by its μ_r and σ_r instead of the
/// training data's, so that its prediction errors are on that model's scale.
ResponseModel FitResponseModel(const ResponseDataset& train, const ResponseModelChoice& choice,
                               const ResponseModel* scale = nullptr);

/// Mean over rows of the normalised prediction error, with history (z from
/// the model's encoder) and without (z ≡ 0, the baseline predictor).
struct ResponseErrors {
  double history = 0.0, no_history = 0.0;
  std::size_t rows = 0;
};
ResponseErrors EvaluateResponseModel(const ResponseModel& model, const ResponseDataset& data);

/// The fit spec (JSON; errors name the file and the JSON pointer):
///   {"name", "train_db", "validation_db", "output", "seed",
///    "candidates": {"model_class": [...], "history_intervals": [...], "ridge_lambda": [...]},
///    "response_scale_from": MODEL_FILE (optional: standardise by that model's μ_r, σ_r)}
/// Paths are relative to the spec's folder.
struct InteractionFitSpec : FitSpecPaths {
  std::int64_t seed = 1;
  std::filesystem::path response_scale_from;  ///< empty: the training data's own scale
  std::vector<ResponseModelChoice> candidates;
};
InteractionFitSpec LoadInteractionFitSpec(const std::filesystem::path& file);

struct InteractionFitSummary {
  std::vector<std::pair<ResponseModelChoice, ResponseErrors>> validation;  ///< per candidate
  std::size_t chosen = 0;
  std::size_t train_rows = 0;
  std::filesystem::path output;
};

/// Loads both databases, fits every candidate, keeps the best on validation
/// and writes it to the spec's output with provenance.
InteractionFitSummary FitInteraction(const InteractionFitSpec& spec);

/// What `tracer fit interaction` prints: every candidate's validation error
/// with and without history, the chosen one marked.
std::string FormatInteractionFit(const InteractionFitSummary& s);

}  // namespace tracer
