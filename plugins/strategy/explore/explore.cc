// Strategy plugin `explore`: the data-collection Strategy of the Interaction
// layer (docs/interaction.md). It heads for the goal (ω_z proportional to
// the goal's bearing) while drawing v_x and h_body uniformly from their
// ranges and adding a random yaw-rate offset, all held for `hold_decisions`
// decisions, so that the responses the Interaction model learns from cover
// the commands a Strategy may give. Every draw comes from the episode's
// seed: the same spec gives the same episodes.

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/model/portable_random.h"
#include "core/plugin/plugin_abi.h"

namespace tracer::plugins {

class ExploreStrategy final : public StrategyLayer {
 private:
  void DoVisitParams(ParamVisitor& v) override {
    v.Visit({.name = "v_x_min_mps", .unit = "m/s", .description = "lowest forward velocity drawn", .min = -1.0,
             .max = 1.0},
            v_min_);
    v.Visit({.name = "v_x_max_mps", .unit = "m/s", .description = "highest forward velocity drawn", .min = -1.0,
             .max = 1.0},
            v_max_);
    v.Visit({.name = "body_height_min_m", .unit = "m", .description = "lowest trunk height drawn", .min = 0.1,
             .max = 0.6},
            h_min_);
    v.Visit({.name = "body_height_max_m", .unit = "m", .description = "highest trunk height drawn", .min = 0.1,
             .max = 0.6},
            h_max_);
    v.Visit({.name = "heading_gain", .unit = "1/s",
             .description = "yaw rate per radian of goal bearing (steers towards the goal)", .min = 0.0, .max = 5.0},
            heading_gain_);
    v.Visit({.name = "omega_z_noise_radps", .unit = "rad/s",
             .description = "half-width of the uniform yaw-rate offset", .min = 0.0, .max = 1.0},
            omega_noise_);
    v.Visit({.name = "omega_z_limit_radps", .unit = "rad/s", .description = "|ω_z| clip", .min = 0.0, .max = 2.0},
            omega_limit_);
    v.Visit({.name = "seed", .unit = "",
             .description = "0: draws from the episode's seed; else from this seed and the context's name, so "
                            "that conditions differing only in other layers see the same commands",
             .min = 0, .max = 9007199254740992.0},
            seed_);
    v.Visit({.name = "hold_decisions", .unit = "1", .description = "decisions each draw is held for", .min = 1,
             .max = 1000},
            hold_);
  }

  void DoConfigure(const LayerConfig&) override {
    if (v_min_ > v_max_) throw InputError("explore: v_x_min_mps > v_x_max_mps");
    if (h_min_ > h_max_) throw InputError("explore: body_height_min_m > body_height_max_m");
  }

  void DoReset(const EpisodeSetup& episode) override {
    std::uint64_t s = episode.seed;
    if (seed_ > 0) {
      s = SeedChain(static_cast<std::uint64_t>(seed_)).Add(episode.context.name).value();
    }
    rng_ = SplitMix64(s ^ 0x6578706c6f7265ULL);  // "explore"
    decisions_ = 0;
  }

  std::vector<ThetaBound> DoThetaBounds() const override {
    return {{"v_x_mps", v_min_, v_max_}, {"omega_z_radps", -omega_limit_, omega_limit_}, {"body_height_m", h_min_, h_max_}};
  }

  StrategyAction DoAct(const Observation& o, const Task&, const Conditioning&, const InteractionLatent&) override {
    if (decisions_++ % hold_ == 0) {
      v_ = v_min_ + (v_max_ - v_min_) * rng_.Uniform01();
      h_ = h_min_ + (h_max_ - h_min_) * rng_.Uniform01();
      omega_offset_ = omega_noise_ * (2.0 * rng_.Uniform01() - 1.0);
    }
    StrategyAction a;
    a.v_x_mps = v_;
    a.body_height_m = h_;
    const double bearing = std::atan2(o.goal_B_m.y(), o.goal_B_m.x());
    a.omega_z_radps = std::clamp(heading_gain_ * bearing + omega_offset_, -omega_limit_, omega_limit_);
    return a;
  }

  double v_min_ = 0.05, v_max_ = 0.45;
  double h_min_ = 0.22, h_max_ = 0.32;
  double heading_gain_ = 1.0, omega_noise_ = 0.2, omega_limit_ = 0.5;
  std::int64_t hold_ = 5;
  std::int64_t seed_ = 0;
  SplitMix64 rng_{0};
  std::int64_t decisions_ = 0;
  double v_ = 0.0, h_ = 0.28, omega_offset_ = 0.0;
};

}  // namespace tracer::plugins

TRACER_REGISTER_PLUGIN(tracer::plugins::ExploreStrategy, "explore", "1.0.0")
