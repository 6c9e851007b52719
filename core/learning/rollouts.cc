#include "core/learning/rollouts.h"

#include <cmath>

#include "core/common/error.h"
#include "core/learning/trainable_strategy.h"
#include "core/learning/trainer.h"

namespace tracer::learning {

using nlohmann::json;
using policy::PolicyNetwork;

std::array<double, 3> DrawBeta(SplitMix64& rng, int episode) {
  if (episode % 2 == 0) return kConditioningAnchors[(episode / 2) % 4];
  double e[3];
  for (double& x : e) x = -std::log(1.0 - rng.Uniform01());
  const double s = e[0] + e[1] + e[2];
  return {e[0] / s, e[1] / s, 1.0 - e[0] / s - e[1] / s};
}

json StatsJson(const RunningStats& s) {
  return {{"count", s.count},
          {"mean", std::vector<double>(s.mean.data(), s.mean.data() + s.mean.size())},
          {"m2", std::vector<double>(s.m2.data(), s.m2.data() + s.m2.size())}};
}

RunningStats StatsFromJson(const json& j, int n, const std::string& file) {
  RunningStats s(n);
  s.count = j.at("count").get<double>();
  const auto mean = j.at("mean").get<std::vector<double>>();
  const auto m2 = j.at("m2").get<std::vector<double>>();
  if (static_cast<int>(mean.size()) != n || static_cast<int>(m2.size()) != n)
    throw InputError(file + ": observation statistics of " + std::to_string(mean.size()) + " features; expected " +
                     std::to_string(n));
  s.mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), n);
  s.m2 = Eigen::Map<const Eigen::VectorXd>(m2.data(), n);
  return s;
}

json RolloutResultJson(std::size_t index, const RolloutResult& r) {
  const TrainingRolloutRecord& x = r.record;
  return {{"index", index},
          {"return", r.episode_return},
          {"fell", r.fell},
          {"failed", r.failed},
          {"stats", StatsJson(r.stats)},
          {"status", ToString(x.status)},
          {"outcome", ToString(x.outcome)},
          {"n_decisions", x.n_decisions},
          {"failure_reason", x.failure_reason}};
}

namespace {

EpisodeOutcome OutcomeFrom(const std::string& s) {
  for (EpisodeOutcome o : {EpisodeOutcome::kGoal, EpisodeOutcome::kFall, EpisodeOutcome::kTimeout,
                           EpisodeOutcome::kFailed})
    if (s == ToString(o)) return o;
  throw InputError("unknown outcome '" + s + "'");
}

// Gives each rollout's Strategy its network and collects its statistics.
class PolicyHooks final : public TrialHooks {
 public:
  PolicyHooks(const std::vector<const PolicyNetwork*>& nets) : nets_(nets) {}
  void BeforeEpisode(int trial, const EpisodeLayers& layers) override {
    Trainable(layers).UseNetwork(*nets_.at(static_cast<std::size_t>(trial)));
  }
  std::string AfterEpisode(int, const EpisodeLayers& layers, const EpisodeRecord&) override {
    return StatsJson(Trainable(layers).TakeFeatureStats()).dump();
  }

 private:
  static TrainableStrategy& Trainable(const EpisodeLayers& layers) {
    auto* t = dynamic_cast<TrainableStrategy*>(layers.strategy);
    if (t == nullptr) throw InputError("the Strategy plugin cannot be trained (it is not a TrainableStrategy)");
    return *t;
  }
  const std::vector<const PolicyNetwork*>& nets_;
};

}  // namespace

RolloutResult RolloutResultFromJson(const json& row, int n, const std::string& file) {
  RolloutResult r;
  r.episode_return = row.at("return").get<double>();
  r.fell = row.at("fell").get<int>();
  r.failed = row.at("failed").get<int>();
  r.stats = StatsFromJson(row.at("stats"), n, file);
  r.record.status = ParseEpisodeStatus(row.at("status").get<std::string>());
  r.record.outcome = OutcomeFrom(row.at("outcome").get<std::string>());
  r.record.n_decisions = row.at("n_decisions").get<int>();
  r.record.failure_reason = row.at("failure_reason").get<std::string>();
  r.record.episode_return = r.episode_return;
  return r;
}

std::vector<RolloutResult> EvaluateRollouts(PluginRegistry& registry, const RolloutSetting& setting,
                                            const std::vector<PolicyNetwork>& nets,
                                            const std::vector<Rollout>& rollouts, const std::vector<std::size_t>& which,
                                            int jobs) {
  const ExperimentSpec& spec = *setting.spec;
  const double horizon = std::ceil(spec.task.timeout_s / spec.timing.dt_decision_s - 1e-9);
  std::vector<TrialInputs> trials;
  std::vector<const PolicyNetwork*> net_of;
  for (const std::size_t i : which) {
    const Rollout& r = rollouts.at(i);
    trials.push_back({spec.LayersOf(spec.training_layers), spec.contexts.at(static_cast<std::size_t>(r.context)).terrain,
                      Preference(r.beta), r.seed,
                      // A training context's perturbation: drawn per rollout, the same
                      // for the two sides of an antithetic pair (they share the seed).
                      static_cast<std::int64_t>(static_cast<std::uint64_t>(r.seed) >> 1)});
    net_of.push_back(&nets.at(r.direction < 0 ? 0 : 1 + 2 * r.direction + (r.sign > 0 ? 0 : 1)));
  }
  std::vector<RolloutResult> results(which.size());
  std::deque<int> queue;
  for (int k = 0; k < static_cast<int>(which.size()); ++k) queue.push_back(k);
  PolicyHooks hooks(net_of);
  TrialRunOptions run;
  run.jobs = jobs;
  RunTrials(registry, setting.trial, trials, std::move(queue), run, &hooks, [&](int k, TrialResult t) {
    const Rollout& r = rollouts.at(which[static_cast<std::size_t>(k)]);
    const EpisodeRecord& rec = t.record;
    RolloutResult& out = results[static_cast<std::size_t>(k)];
    out.episode_return = EpisodeScore(rec.decisions, r.beta, setting.objective, horizon);
    out.fell = rec.result.outcome == EpisodeOutcome::kFall;
    out.failed = !rec.done();
    if (out.failed) out.episode_return -= spec.metrics.fall_penalty;  // never reward a crash
    out.stats = t.payload.empty() ? RunningStats(setting.num_features)
                                  : StatsFromJson(json::parse(t.payload), setting.num_features, "worker");
    out.record = {static_cast<int>(which[static_cast<std::size_t>(k)]), r.direction, r.sign,
                  spec.contexts.at(static_cast<std::size_t>(r.context)).name, r.beta, static_cast<std::int64_t>(r.seed),
                  rec.status, rec.result.outcome, out.episode_return, static_cast<int>(rec.decisions.size()),
                  rec.result.failure_reason};
  });
  return results;
}

}  // namespace tracer::learning
