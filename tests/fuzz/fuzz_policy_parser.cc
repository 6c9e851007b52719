// libFuzzer target: the policy-file parser PolicyNetwork::FromJson
// (docs/reliability.md). Input: any bytes, parsed as JSON as FromFile does.
// Contract checked: bad input raises InputError and nothing else; an
// accepted policy round-trips through ToJson and gives a finite, in-bounds
// action for a zero feature vector.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/learning/policy_network.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;  // FromFile reports "not valid JSON" before FromJson
  try {
    const tracer::policy::PolicyNetwork p = tracer::policy::PolicyNetwork::FromJson(j, "fuzz_policy.json");
    const tracer::policy::PolicyNetwork again = tracer::policy::PolicyNetwork::FromJson(p.ToJson(), "round trip");
    if (again.Parameters() != p.Parameters()) std::abort();
    const tracer::StrategyAction a = p.Act(Eigen::VectorXd::Zero(p.num_inputs()));
    for (const tracer::policy::ActionComponent& c : p.action_space().components) {
      const std::optional<double> v = tracer::policy::ActionValue(a, c.name);
      if (!v || !(*v >= c.lower && *v <= c.upper)) std::abort();
    }
  } catch (const tracer::InputError&) {
  }
  return 0;
}
