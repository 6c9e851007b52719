#include "analysis/calibration/sweep_evaluation.h"

#include <fmt/core.h>

#include <cmath>
#include <functional>
#include <limits>

#include <nlohmann/json.hpp>

#include "analysis/calibration/calibration.h"
#include "core/calibration/outcome.h"
#include "core/calibration/regret_model.h"
#include "core/common/error.h"

namespace tracer::analysis {

using calibration::CalibrationTable;
using calibration::NormalisedOutcome;
using nlohmann::json;

namespace {

constexpr std::array<const char*, 3> kComponent = {"completion_time_s", "attitude_rms_rad", "energy_J"};
constexpr std::array<const char*, 3> kAnchorRole = {"anchor:motion", "anchor:stability", "anchor:energy"};

// The corner a preference is, or −1.
int Corner(const std::array<double, 3>& eta) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(eta[k] - 1.0) < 1e-9) return k;
  return -1;
}

std::size_t CandidateWithRole(const CalibrationTable& t, const std::string& role, const std::string& where) {
  for (std::size_t b = 0; b < t.candidates.size(); ++b)
    if (t.candidates[b].role == role) return b;
  throw InputError(where + ": expected a condition of role " + role + " (the Table I anchor), found none");
}

void SameCandidates(const calibration::RegretModel& m, const CalibrationTable& t, const std::string& model_file,
                    const std::string& db) {
  const std::optional<std::size_t> b = calibration::FirstCandidateDifference(m.candidates, t.candidates);
  if (!b) return;
  if (*b == std::min(m.candidates.size(), t.candidates.size()))
    throw InputError(fmt::format("{}: the model has {} candidates, the sweep {} ({} conditions)", model_file,
                                 m.candidates.size(), db, t.candidates.size()));
  throw InputError(fmt::format("{}: /candidates/{}: the model's β {} differs from the sweep {}'s condition '{}' β {}",
                               model_file, *b, FormatTriple(m.candidates[*b].beta), db, t.candidates[*b].name,
                               FormatTriple(t.candidates[*b].beta)));
}

double Number(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>()
                                                                 : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

SweepEvaluation EvaluateOnSweep(const std::filesystem::path& test_db, const std::filesystem::path& fit_spec_path) {
  const calibration::ObjectiveFitSpec spec = calibration::LoadObjectiveFitSpec(fit_spec_path);
  const std::string model_file = spec.output.string();
  if (spec.selection != calibration::kSelectLeaveOneContextOut)
    throw InputError(spec.file.string() + ": /selection: expected \"" + calibration::kSelectLeaveOneContextOut +
                     "\" (the baselines are rebuilt from the pooled sweeps), found \"" + spec.selection + "\"");
  const calibration::RegretModelFile model = calibration::LoadRegretModel(spec.output);
  if (model.provenance.value("fit_spec_sha256", std::string()) != spec.sha256)
    throw InputError(model_file + ": /provenance/fit_spec_sha256: expected the sha256 of " + spec.file.string() +
                     " (the model its fit wrote), found another: refit with tracer fit objective");
  const CalibrationTable train = calibration::LoadCalibrationTable(spec.train_db);
  const CalibrationTable validation = calibration::LoadCalibrationTable(spec.validation_db);
  const CalibrationTable test = calibration::LoadCalibrationTable(test_db);
  for (const CalibrationTable* fitted : {&train, &validation})
    if (fitted->identity_hash == test.identity_hash)
      throw InputError(test_db.string() + ": expected a sweep the model was not fitted or chosen on, found " +
                       fitted->experiment + " (" + (fitted == &train ? "/train_db" : "/validation_db") + " of " +
                       spec.file.string() + ")");
  SameCandidates(model.model, test, model_file, test_db.string());
  const CalibrationTable pool = CalibrationTable::Pool(train, "train", validation, "validation");

  SweepEvaluation e;
  e.test_experiment = test.experiment;
  e.model_file = model_file;
  e.model_label = model.model.choice.Label();
  e.model_sha256 = model.sha256;
  e.contexts = test.contexts;
  for (const calibration::Candidate& c : test.candidates) e.candidates.push_back(c.name);
  e.preferences = spec.preferences;
  e.repeats = test.repeats;
  const json& curse = model.provenance.value("winners_curse", json::object());
  e.selection_curse.n = static_cast<int>(Number(curse, "pairs"));
  e.selection_curse.mean_predicted = Number(curse, "mean_predicted_omega");
  e.selection_curse.mean_realised = Number(curse, "mean_realised_omega");
  e.selection_curse.pearson_r = Number(curse, "pearson_r");

  // The baselines as the choice saw them.
  const std::string context_free_label =
      model.provenance.value("context_free", json::object()).value("model", std::string());
  std::optional<calibration::RegretModel> context_free;
  for (const calibration::RegretModelChoice& c : spec.candidates)
    if (c.Label() == context_free_label) context_free = calibration::FitRegretModel(pool, c);
  const double direct_lambda = Number(model.provenance, "direct_lambda");
  if (!std::isfinite(direct_lambda))
    throw InputError(model_file + ": /provenance/direct_lambda: expected the direct regression's λ, found none");
  const calibration::DirectBetaRegression direct(pool, spec.preferences, direct_lambda);

  using Pick = std::function<std::size_t(std::size_t context, std::size_t preference)>;
  auto add = [&](const std::string& name, const std::string& description, const Pick& pick) {
    SweepEvaluation::Method m{name, description, {}, {}, {}, {}, 0.0, {}};
    std::vector<double> per_context(test.contexts.size(), 0.0);
    for (std::size_t p = 0; p < e.preferences.size(); ++p) {
      m.picks.emplace_back();
      m.regret.emplace_back();
      for (std::size_t c = 0; c < test.contexts.size(); ++c) {
        const std::size_t b = pick(c, p);
        m.picks.back().push_back(b);
        m.regret.back().push_back(test.Regret(c, b, e.preferences[p]));
        per_context[c] += m.regret.back().back() / static_cast<double>(e.preferences.size());
      }
      double mean = 0;
      for (double r : m.regret.back()) mean += r / static_cast<double>(test.contexts.size());
      m.mean_regret.push_back(mean);
      m.regret_ci95.push_back(BootstrapMeanCi95(m.regret.back()));
    }
    for (double r : per_context) m.mean += r / static_cast<double>(per_context.size());
    m.ci95 = BootstrapMeanCi95(per_context);
    e.methods.push_back(std::move(m));
  };
  add("calibrated", e.model_label, [&](std::size_t c, std::size_t p) {
    return model.model.Select(test.features[c], e.preferences[p]);
  });
  if (context_free)
    add("context-free", context_free_label + ", one β per η", [&](std::size_t c, std::size_t p) {
      return context_free->Select(test.features[c], e.preferences[p]);
    });
  add("direct", fmt::format("context → β ridge λ={:g}", direct_lambda),
      [&](std::size_t c, std::size_t p) { return direct.Pick(test.features[c], p); });
  add("beta_eq_eta", "the candidate equal (or nearest) to η",
      [&](std::size_t, std::size_t p) { return calibration::AnchorPick(test, e.preferences[p]); });
  add("table1_anchor", "the paper's conditioning for a corner η, β = η otherwise", [&](std::size_t, std::size_t p) {
    const int k = Corner(e.preferences[p]);
    return k < 0 ? calibration::AnchorPick(test, e.preferences[p]) : CandidateWithRole(test, kAnchorRole[k], test_db.string());
  });
  add("oracle", "the per-context best candidate of the test sweep",
      [&](std::size_t c, std::size_t p) { return test.Oracle(c, e.preferences[p]); });

  // Calibrated against each baseline.
  const SweepEvaluation::Method& cal = e.methods.front();
  std::vector<PairedComparison*> family;
  for (std::size_t i = 1; i + 1 < e.methods.size(); ++i) {
    const SweepEvaluation::Method& base = e.methods[i];
    for (int p = -1; p < static_cast<int>(e.preferences.size()); ++p) {
      SweepEvaluation::Comparison cmp{base.name, p, {}, {}};
      for (std::size_t c = 0; c < test.contexts.size(); ++c) {
        double d = 0;
        if (p >= 0) {
          d = base.regret[static_cast<std::size_t>(p)][c] - cal.regret[static_cast<std::size_t>(p)][c];
        } else {
          for (std::size_t q = 0; q < e.preferences.size(); ++q)
            d += (base.regret[q][c] - cal.regret[q][c]) / static_cast<double>(e.preferences.size());
        }
        cmp.differences.push_back(d);
      }
      cmp.stats = ComparePaired(cmp.differences, 1e-12);
      e.comparisons.push_back(std::move(cmp));
    }
  }
  for (SweepEvaluation::Comparison& c : e.comparisons) family.push_back(&c.stats);
  ApplyHolm(family);

  // Physical outcome against Balanced, for the corner preferences.
  std::optional<std::size_t> balanced;
  for (std::size_t b = 0; b < test.candidates.size(); ++b)
    if (test.candidates[b].role == "balanced") balanced = b;
  for (std::size_t p = 0; balanced && p < e.preferences.size(); ++p) {
    const int k = Corner(e.preferences[p]);
    if (k < 0) continue;
    for (const SweepEvaluation::Method& m : e.methods) {
      if (m.name == "oracle") continue;
      SweepEvaluation::Physical ph{m.name, kComponent[k], static_cast<int>(p), 0, 0};
      for (std::size_t c = 0; c < test.contexts.size(); ++c) {
        const std::size_t b = m.picks[p][c];
        if (test.GoalShare(c, b) < 1.0 || test.GoalShare(c, *balanced) < 1.0) continue;
        ++ph.compared;
        ph.lower += test.GoalOutcome(c, b)[k] < test.GoalOutcome(c, *balanced)[k];
      }
      e.physical.push_back(ph);
    }
  }

  std::vector<double> predicted, realised, gap(test.contexts.size(), 0.0);
  for (std::size_t p = 0; p < e.preferences.size(); ++p)
    for (std::size_t c = 0; c < test.contexts.size(); ++c) {
      const std::size_t b = cal.picks[p][c];
      predicted.push_back(calibration::Omega(e.preferences[p], model.model.Predict(test.features[c], b)));
      realised.push_back(calibration::Omega(e.preferences[p], test.outcome[c][b]));
      gap[c] += (realised.back() - predicted.back()) / static_cast<double>(e.preferences.size());
    }
  e.curse = calibration::CalibrationOfPicks(predicted, realised);
  for (double g : gap) e.curse_gap += g / static_cast<double>(gap.size());
  e.curse_gap_ci95 = BootstrapMeanCi95(gap);
  return e;
}

namespace {

std::string Interval(const std::array<double, 2>& ci) { return fmt::format("[{:+.3f}, {:+.3f}]", ci[0], ci[1]); }

std::string PreferenceName(const SweepEvaluation& e, int p) {
  return p < 0 ? std::string("mean over η") : FormatTriple(e.preferences[static_cast<std::size_t>(p)]);
}

}  // namespace

std::string RenderSweepEvaluationMarkdown(const SweepEvaluation& e) {
  std::string o = fmt::format("# Calibration on a fresh sweep: {}\n\n", e.test_experiment);
  o += fmt::format("Model `{}` ({}, sha256 {}…); {} contexts × {} repeats; regret = Ω_η of the pick − the sweep's "
                   "best, 95 % cluster-bootstrap intervals over contexts.\n\n",
                   e.model_file, e.model_label, e.model_sha256.substr(0, 12), e.contexts.size(), e.repeats);
  o += "| method | what | mean regret [95 % CI] |";
  for (const auto& eta : e.preferences) o += " " + FormatTriple(eta) + " |";
  o += "\n|---|---|---|";
  for (std::size_t p = 0; p < e.preferences.size(); ++p) o += "---|";
  o += "\n";
  for (const SweepEvaluation::Method& m : e.methods) {
    o += fmt::format("| {} | {} | {:.3f} [{:.3f}, {:.3f}] |", m.name, m.description, m.mean, m.ci95[0], m.ci95[1]);
    for (double r : m.mean_regret) o += fmt::format(" {:.3f} |", r);
    o += "\n";
  }
  o += "\n## Calibrated against each baseline\n\nd = the baseline's regret − the calibrated pick's (d > 0: calibrated "
       "better), paired over contexts; Holm over the table's Wilcoxon tests.\n\n";
  o += "| baseline | η | mean d [95 % CI] | better / worse / tied | Wilcoxon p | Holm p |\n|---|---|---|---|---|---|\n";
  for (const SweepEvaluation::Comparison& c : e.comparisons)
    o += fmt::format("| {} | {} | {:+.3f} {} | {} / {} / {} | {:.3g} | {:.3g} |\n", c.baseline,
                     PreferenceName(e, c.preference), c.stats.mean_difference, Interval(c.stats.ci95), c.stats.better,
                     c.stats.worse, c.stats.ties, c.stats.wilcoxon_p, c.stats.holm_p);
  o += "\n## Physical outcome against Balanced\n\nContexts where the pick and Balanced reached the goal in every repeat; "
       "the component the corner η asks for.\n\n| η | component | method | lower than Balanced |\n|---|---|---|---|\n";
  for (const SweepEvaluation::Physical& ph : e.physical)
    o += fmt::format("| {} | {} | {} | {}/{} |\n", PreferenceName(e, ph.preference), ph.component, ph.method, ph.lower,
                     ph.compared);
  o += fmt::format(
      "\n## Winner's curse\n\nThe model's Ω_η of its own pick against the realised Ω_η: on this sweep {} picks, "
      "predicted {:.3f}, realised {:.3f} (realised − predicted {:+.3f} [{:+.3f}, {:+.3f}], 95 % cluster bootstrap over "
      "contexts), Pearson r {:.3f}; out of sample on the pooled training and validation "
      "sweeps (leave one context out, from the model file) {} picks, predicted {:.3f}, realised {:.3f}, r {:.3f}.\n",
      e.curse.n, e.curse.mean_predicted, e.curse.mean_realised, e.curse_gap, e.curse_gap_ci95[0], e.curse_gap_ci95[1],
      e.curse.pearson_r, e.selection_curse.n,
      e.selection_curse.mean_predicted, e.selection_curse.mean_realised, e.selection_curse.pearson_r);
  return o;
}

std::string RenderSweepEvaluationJson(const SweepEvaluation& e) {
  json methods = json::array();
  for (const SweepEvaluation::Method& m : e.methods) {
    json per = json::array();
    for (std::size_t p = 0; p < e.preferences.size(); ++p) {
      json regret = json::object(), picks = json::object();
      for (std::size_t c = 0; c < e.contexts.size(); ++c) {
        regret[e.contexts[c]] = m.regret[p][c];
        picks[e.contexts[c]] = e.candidates.at(m.picks[p][c]);
      }
      per.push_back({{"eta", e.preferences[p]},
                     {"mean_regret", m.mean_regret[p]},
                     {"ci95", m.regret_ci95[p]},
                     {"regret_by_context", regret},
                     {"pick_by_context", picks}});
    }
    methods.push_back({{"method", m.name}, {"description", m.description}, {"mean_regret", m.mean}, {"ci95", m.ci95},
                       {"per_preference", per}});
  }
  json comparisons = json::array();
  for (const SweepEvaluation::Comparison& c : e.comparisons)
    comparisons.push_back({{"baseline", c.baseline},
                           {"eta", c.preference < 0 ? json("mean") : json(e.preferences[static_cast<std::size_t>(c.preference)])},
                           {"mean_difference", c.stats.mean_difference},
                           {"ci95", c.stats.ci95},
                           {"better", c.stats.better},
                           {"worse", c.stats.worse},
                           {"ties", c.stats.ties},
                           {"wilcoxon_p", c.stats.wilcoxon_p},
                           {"holm_p", c.stats.holm_p}});
  json physical = json::array();
  for (const SweepEvaluation::Physical& ph : e.physical)
    physical.push_back({{"method", ph.method},
                        {"eta", e.preferences[static_cast<std::size_t>(ph.preference)]},
                        {"component", ph.component},
                        {"compared", ph.compared},
                        {"lower_than_balanced", ph.lower}});
  auto curse = [](const calibration::PickCalibration& c) {
    return json{{"pairs", c.n}, {"mean_predicted_omega", c.mean_predicted}, {"mean_realised_omega", c.mean_realised},
                {"pearson_r", c.pearson_r}};
  };
  return json{{"test_experiment", e.test_experiment},
              {"model", {{"file", e.model_file}, {"class", e.model_label}, {"sha256", e.model_sha256}}},
              {"contexts", e.contexts},
              {"repeats", e.repeats},
              {"methods", methods},
              {"comparisons", comparisons},
              {"physical_vs_balanced", physical},
              {"winners_curse",
               {{"test", curse(e.curse)},
                {"test_gap", {{"realised_minus_predicted", e.curse_gap}, {"ci95", e.curse_gap_ci95}}},
                {"selection", curse(e.selection_curse)}}}}
      .dump(1);
}

}  // namespace tracer::analysis
