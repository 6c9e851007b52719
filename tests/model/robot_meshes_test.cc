// Mesh references resolve only inside the robot's package folders, within
// the size caps (core/model/robot_meshes.h).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.h"
#include "core/model/robot_meshes.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

class RobotMeshesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tracer_meshes_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "go2_description/urdf");
    fs::create_directories(root_ / "go2_description/meshes");
    std::ofstream(root_ / "go2_description/meshes/trunk.stl") << "solid trunk";
    std::ofstream(root_ / "go2_description/urdf/hip.dae") << "<COLLADA/>";
    std::ofstream(root_ / "secret.txt") << "not a mesh";
    urdf_ = root_ / "go2_description/urdf/robot.urdf";
  }
  void TearDown() override { fs::remove_all(root_); }

  static std::string Urdf(const std::string& filename) {
    return R"(<robot name="r"><link name="a"><visual><geometry><mesh filename=")" + filename +
           R"("/></geometry></visual></link></robot>)";
  }
  // The error message for one reference ("" when it is accepted).
  std::string Refusal(const std::string& filename) const {
    try {
      ResolveMeshReferences(Urdf(filename), urdf_);
      return {};
    } catch (const InputError& e) {
      return e.what();
    }
  }

  fs::path root_, urdf_;
};

TEST_F(RobotMeshesTest, ResolveNextToTheUrdfAndUnderTheirPackage) {
  const std::string urdf = R"(<robot name="r"><link name="a"><visual><geometry>
      <mesh filename="package://go2_description/meshes/trunk.stl" scale="1 1 1"/></geometry></visual></link>
      <link name="b"><visual><geometry><mesh filename="hip.dae"/></geometry></visual></link>
      <link name="c"><visual><geometry><mesh filename="package://go2_description/meshes/absent.stl"/></geometry>
      </visual></link><link name="d"><visual><geometry><mesh filename="https://example.org/x.stl"/></geometry>
      </visual></link><link name="e"><visual><geometry><mesh filename="hip.dae"/></geometry></visual></link></robot>)";
  const std::vector<MeshReference> refs = ResolveMeshReferences(urdf, urdf_);
  ASSERT_EQ(refs.size(), 4u);  // hip.dae once
  EXPECT_EQ(refs[0].uri, "package://go2_description/meshes/trunk.stl");
  EXPECT_EQ(fs::canonical(refs[0].file), fs::canonical(root_ / "go2_description/meshes/trunk.stl"));
  EXPECT_EQ(fs::canonical(refs[1].file), fs::canonical(root_ / "go2_description/urdf/hip.dae"));
  EXPECT_TRUE(refs[2].file.empty());  // not found: drawn from the collision shapes
  EXPECT_TRUE(refs[3].file.empty());  // another scheme: not resolved
}

TEST_F(RobotMeshesTest, AbsolutePathsOutsideThePackageAreRefused) {
  EXPECT_NE(Refusal("/proc/self/environ").find("mesh '/proc/self/environ': an absolute path outside the robot's package folders"),
            std::string::npos)
      << Refusal("/proc/self/environ");
  EXPECT_NE(Refusal("file:///etc/passwd").find("an absolute path outside"), std::string::npos);
  // Inside the URDF's folder an absolute path is fine.
  EXPECT_EQ(Refusal((root_ / "go2_description/urdf/hip.dae").string()), "");
}

TEST_F(RobotMeshesTest, DotDotEscapesAreRefusedWhetherOrNotTheTargetExists) {
  EXPECT_NE(Refusal("../../secret.txt").find("outside"), std::string::npos) << Refusal("../../secret.txt");
  EXPECT_NE(Refusal("package://go2_description/../secret.txt").find("outside"), std::string::npos);
  EXPECT_NE(Refusal("package://x/../../../../etc/passwd").find("outside"), std::string::npos);
  EXPECT_NE(Refusal("../../no_such_file.stl").find("outside"), std::string::npos);
}

TEST_F(RobotMeshesTest, ASymbolicLinkPointingOutOfThePackageIsRefused) {
  fs::create_symlink(root_ / "secret.txt", root_ / "go2_description/meshes/link.stl");
  EXPECT_NE(Refusal("package://go2_description/meshes/link.stl").find("outside"), std::string::npos);
}

TEST_F(RobotMeshesTest, NonRegularAndOversizedMeshesAreRefused) {
  ASSERT_EQ(::mkfifo((root_ / "go2_description/meshes/fifo.stl").c_str(), 0600), 0);
  EXPECT_NE(Refusal("package://go2_description/meshes/fifo.stl").find("a FIFO (named pipe)"), std::string::npos);
  fs::create_directories(root_ / "go2_description/meshes/dir.stl");
  EXPECT_NE(Refusal("package://go2_description/meshes/dir.stl").find("a directory"), std::string::npos);
  {
    std::ofstream big(root_ / "go2_description/meshes/big.stl");
    big.seekp(static_cast<std::streamoff>(kMaxMeshFileBytes));  // sparse: one byte past the cap
    big.put('x');
  }
  EXPECT_NE(Refusal("package://go2_description/meshes/big.stl").find("above the 16 MiB cap"), std::string::npos)
      << Refusal("package://go2_description/meshes/big.stl");
}

TEST_F(RobotMeshesTest, MeshesTogetherAboveTheTotalCapAreRefused) {
  std::string urdf = "<robot name=\"r\">";
  const int n = static_cast<int>(kMaxMeshTotalBytes / kMaxMeshFileBytes) + 1;
  for (int i = 0; i < n; ++i) {
    const std::string name = "m" + std::to_string(i) + ".stl";
    std::ofstream f(root_ / "go2_description/urdf" / name);
    f.seekp(static_cast<std::streamoff>(kMaxMeshFileBytes - 1));
    f.put('x');
    urdf += "<link name=\"l" + std::to_string(i) + "\"><visual><geometry><mesh filename=\"" + name +
            "\"/></geometry></visual></link>";
  }
  urdf += "</robot>";
  try {
    ResolveMeshReferences(urdf, urdf_);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the robot's meshes together exceed the 64 MiB cap"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tracer
