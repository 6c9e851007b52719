// `tracer bench sim` per terrain family, until the CLI offers a context
// option (core/sim/sim_bench.h):
//   build/tests/sim_bench_tool [--robot go2|aliengo] [--steps N] [--repeats R]
//                              [--at X Y] [--context FILE.json] [NAME ...]
// NAME: one of BenchContextNames() (default: all of them). --context reads a
// context object (the JSON of one element of a spec's "contexts") instead.
// --at resets the robot at (X, Y) instead of the origin. Prints one JSON line
// per context: median and spread of us_per_step over the repeats, and the
// real-time factor of the median.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/json_params.h"
#include "core/sim/sim_bench.h"

int main(int argc, char** argv) {
  using namespace tracer;
  std::string robot = "go2", context_file;
  int steps = 20000, repeats = 5;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--robot") robot = next();
    else if (a == "--steps") steps = std::atoi(next().c_str());
    else if (a == "--repeats") repeats = std::atoi(next().c_str());
    else if (a == "--context") context_file = next();
    else if (a == "--at") {
      at.x() = std::atof(next().c_str());
      at.y() = std::atof(next().c_str());
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "usage: %s [--robot go2|aliengo] [--steps N] [--repeats R] [--at X Y] "
                   "[--context FILE.json] [NAME ...]\n", argv[0]);
      return 2;
    } else {
      names.push_back(a);
    }
  }
  try {
    const RobotModel model =
        RobotModel::FromUrdfFile(std::string(TRACER_SOURCE_DIR) + "/experiments/robots/" + robot + ".urdf");
    std::vector<TerrainContext> contexts;
    if (!context_file.empty()) {
      std::ifstream in(context_file);
      const nlohmann::json doc = nlohmann::json::parse(in);
      std::vector<ValidationIssue> issues;
      TerrainContext c;
      JsonParamReader reader(&doc, context_file, "", &issues);
      c.VisitParams(reader);
      reader.ReportUnknownKeys();
      if (issues.empty()) c.Validate(context_file, "", &issues);
      if (!issues.empty()) throw ValidationError(issues);
      if (c.name.empty()) c.name = context_file;
      contexts.push_back(c);
    }
    if (names.empty() && contexts.empty()) names = BenchContextNames();
    for (const auto& n : names) contexts.push_back(BenchContext(n));
    for (const TerrainContext& c : contexts) {
      std::vector<double> us;
      for (int r = 0; r < repeats; ++r) us.push_back(RunStandingBench(model, c, steps, {}, at).us_per_step);
      std::sort(us.begin(), us.end());
      const double median = us[us.size() / 2];
      std::printf("%s\n", nlohmann::json{{"context", c.name}, {"robot", robot}, {"steps", steps},
                                         {"repeats", repeats}, {"at_m", {at.x(), at.y()}},
                                         {"us_per_step_median", median}, {"us_per_step_min", us.front()},
                                         {"us_per_step_max", us.back()}, {"realtime_factor", 2000.0 / median}}
                              .dump()
                              .c_str());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
