// Simulation faults: exploding velocities and interpenetration are detected
// after every physics step (PhysicsViolation, core/trial/episode.cc)
// and end the episode as `failed` with the reason; non-finite state is
// covered by tests/sim and faults_test.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/trial/episode.h"
#include "core/experiment/runner.h"
#include "core/model/robot_model.h"
#include "core/plugin/registry.h"
#include "core/sim/world.h"
#include "core/store/result_store.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

const fs::path kGo2 = fs::path(TRACER_SOURCE_DIR) / "experiments/robots/go2.urdf";

TerrainContext Flat() {
  TerrainContext c;
  c.name = "flat";
  c.terrain.type = "flat";
  return c;
}

TEST(PhysicsViolationTest, StandingRobotIsWithinBounds) {
  const RobotModel robot = RobotModel::FromUrdfFile(kGo2);
  World world(robot, Flat());
  world.Reset(Eigen::Vector3d::Zero(), 0.0, robot.home_q_rad());
  EXPECT_EQ(PhysicsViolation(world), "");
  for (int i = 0; i < 50; ++i) world.Step(JointTorques{Eigen::VectorXd::Zero(robot.num_joints())});
  EXPECT_EQ(PhysicsViolation(world), "");
}

TEST(PhysicsViolationTest, TrunkSpeedAndRateBeyondTheBoundsAreExplodingVelocity) {
  const RobotModel robot = RobotModel::FromUrdfFile(kGo2);
  World world(robot, Flat());
  world.Reset(Eigen::Vector3d(0, 0, 0.5), 0.0, robot.home_q_rad());
  world.SetBaseVelocity(Eigen::Vector3d(0, 0, -80.0), Eigen::Vector3d::Zero());
  EXPECT_NE(PhysicsViolation(world).find("exploding velocity: trunk at 80 m/s, bound 50 m/s"), std::string::npos)
      << PhysicsViolation(world);
  world.SetBaseVelocity(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 300.0));
  EXPECT_NE(PhysicsViolation(world).find("exploding velocity: trunk turning at 300 rad/s"), std::string::npos)
      << PhysicsViolation(world);
}

TEST(PhysicsViolationTest, JointSpeedBeyondTheBoundIsExplodingVelocity) {
  const RobotModel robot = RobotModel::FromUrdfFile(ABSURD_ROBOT_URDF);  // effort limits 10^6 N*m
  World world(robot, Flat());
  world.Reset(Eigen::Vector3d(0, 0, 0.5), 0.0, robot.home_q_rad());
  world.Step(JointTorques{Eigen::VectorXd::Constant(robot.num_joints(), 1e6)});
  PhysicsBounds joints_only;
  joints_only.max_base_speed_mps = joints_only.max_base_rate_radps = 1e9;
  const std::string why = PhysicsViolation(world, joints_only);
  EXPECT_NE(why.find("exploding velocity: joint 0 ("), std::string::npos) << why;
  EXPECT_NE(why.find("rad/s, bound 301 rad/s"), std::string::npos) << why;  // 10 x the Go2 hip's 30.1 rad/s
}

TEST(PhysicsViolationTest, RobotInsideTheGroundIsInterpenetrationButNotOffTheGrid) {
  const RobotModel robot = RobotModel::FromUrdfFile(kGo2);
  World flat(robot, Flat());
  flat.Reset(Eigen::Vector3d(0, 0, -0.2), 0.0, robot.home_q_rad());  // 20 cm into the ground
  EXPECT_NE(PhysicsViolation(flat).find("interpenetration: foot FL 0.2 m into the terrain, bound 0.05 m"),
            std::string::npos)
      << PhysicsViolation(flat);

  TerrainContext small;
  small.name = "small";
  small.terrain.type = "perlin";
  small.terrain.size_x_m = 2.0;
  small.terrain.size_y_m = 2.0;
  World rough(robot, small);
  rough.Reset(Eigen::Vector3d(0, 0, -0.2), 0.0, robot.home_q_rad());
  EXPECT_NE(PhysicsViolation(rough).find("interpenetration"), std::string::npos) << PhysicsViolation(rough);
  // Beyond the edge of the grid there is no ground to penetrate (the robot
  // would fall there; that is a fall, not a simulation fault).
  rough.Reset(Eigen::Vector3d(10.0, 10.0, -0.2), 0.0, robot.home_q_rad());
  EXPECT_EQ(PhysicsViolation(rough), "");
}

// SpherePenetration_m against closed forms: on flat ground and on a plane
// slope the distance to the surface is the height gap times cos(slope); beside
// a step's riser the height gap under the centre is large while the sphere
// barely reaches into the ramp (Bullet's riser spans one grid cell).
TEST(PhysicsViolationTest, SpherePenetrationIsMeasuredAlongTheSurfaceNormal) {
  const double r = 0.02, search = 0.12;
  TerrainContext slope;
  slope.name = "slope";
  slope.terrain.type = "slope";
  slope.terrain.slope_rad = 0.4;
  slope.terrain.size_x_m = 4.0;
  slope.terrain.size_y_m = 2.0;
  const TerrainMap flat_map = TerrainMap::FromContext(Flat());
  const TerrainMap slope_map = TerrainMap::FromContext(slope);
  EXPECT_EQ(SpherePenetration_m(flat_map, Eigen::Vector3d(0.3, 0.1, 0.05), r, search), 0.0);
  EXPECT_NEAR(SpherePenetration_m(flat_map, Eigen::Vector3d(0.3, 0.1, 0.01), r, search), 0.01, 1e-3);
  EXPECT_NEAR(SpherePenetration_m(flat_map, Eigen::Vector3d(0.3, 0.1, -0.03), r, search), 0.05, 1e-3);
  // Deeper than the search radius: the height gap.
  EXPECT_NEAR(SpherePenetration_m(flat_map, Eigen::Vector3d(0.3, 0.1, -0.3), r, search), 0.32, 1e-9);
  for (const double gap : {0.01, -0.01, -0.03}) {
    const double x = 1.2, h = slope_map.HeightAt(x, 0.0);
    ASSERT_GT(h, 0.1);  // on the incline, past the landing
    EXPECT_NEAR(SpherePenetration_m(slope_map, Eigen::Vector3d(x, 0.0, h + gap), r, search),
                std::max(0.0, r - gap * std::cos(0.4)), 2e-3)
        << "gap " << gap;
  }
  TerrainContext stairs;
  stairs.name = "stairs";
  stairs.terrain.type = "stairs";
  stairs.terrain.step_height_m = 0.1;
  stairs.terrain.size_x_m = 4.0;
  stairs.terrain.size_y_m = 2.0;
  const TerrainMap stairs_map = TerrainMap::FromContext(stairs);
  // The first riser rises within one cell before x = 0.5; find that cell.
  double x_top = 0.3;
  while (stairs_map.HeightAt(x_top, 0.0) < 0.1 - 1e-9) x_top += 0.001;
  const double x_bottom = x_top - stairs.terrain.resolution_m;
  ASSERT_NEAR(stairs_map.HeightAt(x_bottom, 0.0), 0.0, 1e-9);
  // A foot on the lower tread (its lowest point at z = 0) pushed 3/4 of a
  // cell into the ramp z = k (x − x_bottom): its centre is below the ramp,
  // at distance (k dx − r) / √(1 + k²) from it.
  const double k = 0.1 / stairs.terrain.resolution_m;
  const double dx = 0.75 * stairs.terrain.resolution_m;
  const Eigen::Vector3d c(x_bottom + dx, 0.0, r);
  const double height_gap = stairs_map.HeightAt(c.x(), 0.0) - (c.z() - r);
  EXPECT_GT(height_gap, 0.05);  // what the height test alone would call a fault
  const double expected = r + (k * dx - r) / std::sqrt(1.0 + k * k);
  EXPECT_LT(expected, 0.05);
  EXPECT_NEAR(SpherePenetration_m(stairs_map, c, r, search), expected, 2e-3);
}

// (condition/context, status, failure_reason) rows of a sweep.
std::vector<std::array<std::string, 3>> Sweep(const std::vector<std::string>& sets, const fs::path& db) {
  PluginRegistry registry{{fs::path(TRACER_PLUGIN_DIR)}};
  const ExperimentSpec spec =
      LoadSpec(fs::path(TRACER_SOURCE_DIR) / "tests/fixtures/specs/sim_faults.json", sets, registry);
  RunOptions o;
  o.db = db;
  o.jobs = 1;
  RunSweep(spec, registry, o);
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  std::vector<std::array<std::string, 3>> rows;
  for (const auto& r : store->Query("SELECT c.name, e.status, coalesce(e.failure_reason, '') FROM episode e "
                                    "JOIN context c USING (context_id) ORDER BY e.episode_id")
                           .rows)
    rows.push_back({std::get<std::string>(r[0]), std::get<std::string>(r[1]), std::get<std::string>(r[2])});
  EXPECT_EQ(std::get<std::string>(store->Query("PRAGMA integrity_check").rows[0][0]), "ok");
  return rows;
}

TEST(SimFaultsTest, CompliantGroundIsNotAFaultButSinkingThroughItIs) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_sim_faults_soft_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // Standing on 2e3 N/m ground the feet sink centimetres: within the bound
  // that grows with the ground's expected sinkage, so the episode is done.
  const auto rows = Sweep({}, dir / "soft.sqlite");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][0], "sound");
  EXPECT_EQ(rows[0][1], "done") << rows[0][2];
  EXPECT_EQ(rows[1][0], "soft_2e3");
  EXPECT_EQ(rows[1][1], "done") << rows[1][2];
  // At 10 N/m the robot sinks: by default its trunk drops below the fall
  // height first (a fall, status done) ...
  EXPECT_EQ(rows[2][0], "quicksand");
  EXPECT_EQ(rows[2][1], "done") << rows[2][2];
  // ... and with the fall test lowered, the feet go deeper than any
  // compliant contact (max_ground_sinkage_m): a simulation fault.
  const auto deep = Sweep({"metrics.fall_height_fraction=0.05"}, dir / "deep.sqlite");
  ASSERT_EQ(deep.size(), 3u);
  EXPECT_EQ(deep[1][1], "done") << deep[1][2];
  EXPECT_EQ(deep[2][1], "failed");
  EXPECT_NE(deep[2][2].find("simulation: interpenetration: foot"), std::string::npos) << deep[2][2];
  EXPECT_NE(deep[2][2].find("bound 0.15 m"), std::string::npos) << deep[2][2];
  EXPECT_NE(deep[2][2].find(" at t = "), std::string::npos) << deep[2][2];
  fs::remove_all(dir);
}

TEST(SimFaultsTest, AbsurdTorquesEndTheEpisodeAsExplodingVelocity) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_sim_faults_wild_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto rows = Sweep({std::string("execution={\"plugin\": \"wild_execution\", \"path\": \"") + FIXTURE_PLUGIN_DIR +
                               "/tracer_wild_execution.so\"}",
                           std::string("robot=\"") + ABSURD_ROBOT_URDF + "\""},
                          dir / "wild.sqlite");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    EXPECT_EQ(r[1], "failed") << r[0];
    EXPECT_NE(r[2].find("simulation: exploding velocity"), std::string::npos) << r[0] << ": " << r[2];
  }
  fs::remove_all(dir);
}

// Optimiser failures are values, not faults: counted per episode from the
// Execution layer's solve records, one solver_stat row per solve.
TEST(SimFaultsTest, SolverFailuresAreCountedPerEpisode) {
  const fs::path dir = fs::temp_directory_path() / ("tracer_sim_faults_solver_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path db = dir / "solver.sqlite";
  Sweep({std::string("execution={\"plugin\": \"solver_stub_execution\", \"path\": \"") + FIXTURE_PLUGIN_DIR +
             "/tracer_solver_stub_execution.so\", \"params\": {\"solve_every\": 100}}",
         "contexts.1.contact_stiffness_Npm=0", "contexts.1.contact_damping_Nspm=0",
         "contexts.2.contact_stiffness_Npm=0", "contexts.2.contact_damping_Nspm=0"},
        db);
  auto store = ResultStore::Open(db, ResultStore::Access::kReadOnly);
  const QueryResult e = store->Query(
      "SELECT status, n_decisions, n_solves, n_solve_failures, "
      "(SELECT count(*) FROM solver_stat s WHERE s.episode_id = e.episode_id), "
      "(SELECT group_concat(converged, '') FROM (SELECT converged FROM solver_stat s "
      " WHERE s.episode_id = e.episode_id ORDER BY seq)) FROM episode e ORDER BY episode_id");
  ASSERT_EQ(e.rows.size(), 3u);
  for (const auto& r : e.rows) {
    EXPECT_EQ(std::get<std::string>(r[0]), "done");
    EXPECT_EQ(std::get<std::int64_t>(r[1]), 5);  // 1 s at 0.2 s per decision, 100 steps each
    EXPECT_EQ(std::get<std::int64_t>(r[2]), 5);
    EXPECT_EQ(std::get<std::int64_t>(r[3]), 2);
    EXPECT_EQ(std::get<std::int64_t>(r[4]), 5);
    EXPECT_EQ(std::get<std::string>(r[5]), "10101");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tracer
