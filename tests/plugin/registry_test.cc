#include "core/plugin/registry.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/common/error.h"
#include "core/common/param_list.h"
#include "core/plugin/plugin_abi.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;

fs::path Fixture(const std::string& name) { return fs::path(FIXTURE_PLUGIN_DIR) / ("tracer_" + name + ".so"); }

// Loads `name` from the fixture folder and returns the error message.
std::string LoadError(PluginRegistry& r, const std::string& name) {
  try {
    r.LoadFile(Fixture(name));
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(no error)";
}

class RegistryTest : public ::testing::Test {
 protected:
  PluginRegistry registry_{{fs::path(TRACER_PLUGIN_DIR)}};
};

TEST_F(RegistryTest, LoadsBuiltInPluginsWithProvenance) {
  EXPECT_TRUE(registry_.DiscoverAll().empty());
  const PluginDescriptor& anchor = registry_.Resolve("anchor", LayerKind::kObjective);
  EXPECT_EQ(anchor.layer, LayerKind::kObjective);
  EXPECT_EQ(anchor.version, "1.0.0");
  EXPECT_EQ(anchor.sha256.size(), 64u);
  EXPECT_NE(anchor.build_id.find("anchor-"), std::string::npos);
  EXPECT_TRUE(fs::path(anchor.path).is_absolute());
  EXPECT_EQ(registry_.Resolve("none", LayerKind::kInteraction).name, "none");
  EXPECT_EQ(registry_.Resolve("constant", LayerKind::kStrategy).name, "constant");
}

TEST_F(RegistryTest, RejectsMissingSymbol) {
  const std::string msg = LoadError(registry_, "no_symbol");
  EXPECT_NE(msg.find("tracer_no_symbol.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'symbol'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tracer_plugin_info"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such symbol"), std::string::npos) << msg;
}

TEST_F(RegistryTest, RejectsAbiVersionTooNew) {
  const std::string msg = LoadError(registry_, "abi_too_new");
  EXPECT_NE(msg.find("'abi_version': expected " + std::to_string(TRACER_PLUGIN_ABI_VERSION) + ", found " +
                     std::to_string(TRACER_PLUGIN_ABI_VERSION + 1)), std::string::npos) << msg;
  EXPECT_NE(msg.find("tracer_abi_too_new.so"), std::string::npos) << msg;
}

TEST_F(RegistryTest, RejectsInfoSizeMismatch) {
  const std::string msg = LoadError(registry_, "size_mismatch");
  const std::string want = "'info_size': expected " + std::to_string(sizeof(TracerPluginInfo)) + ", found " +
                           std::to_string(sizeof(TracerPluginInfo) - 8);
  EXPECT_NE(msg.find(want), std::string::npos) << msg;
}

TEST_F(RegistryTest, RejectsUnknownLayer) {
  const std::string msg = LoadError(registry_, "wrong_layer");
  EXPECT_NE(msg.find("'layer'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found 9"), std::string::npos) << msg;
}

TEST_F(RegistryTest, RejectsPluginOfAnotherLayerThanRequested) {
  registry_.LoadFile(Fixture("good_strategy"));
  try {
    registry_.Resolve("good_strategy", LayerKind::kExecution);
    FAIL() << "no error";
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'layer': expected execution (plugin 'good_strategy'), found strategy"), std::string::npos)
        << msg;
  }
}

TEST_F(RegistryTest, RejectsOldInterfaceVersion) {
  const std::string msg = LoadError(registry_, "old_interface");
  const std::uint32_t now = InterfaceVersion(LayerKind::kStrategy);
  EXPECT_NE(msg.find("'interface_version': expected " + std::to_string(now) + " for the strategy interface, found " +
                     std::to_string(now - 1)),
            std::string::npos)
      << msg;
}

TEST_F(RegistryTest, RejectsDuplicateName) {
  registry_.Resolve("constant", LayerKind::kStrategy);
  const std::string msg = LoadError(registry_, "duplicate_name");
  EXPECT_NE(msg.find("'name'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'constant', already loaded from"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tracer_constant.so"), std::string::npos) << msg;
}

TEST_F(RegistryTest, ReportsThrowingConstructor) {
  registry_.LoadFile(Fixture("throwing_ctor"));
  try {
    registry_.Create("throwing_ctor");
    FAIL() << "no error";
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tracer_throwing_ctor.so"), std::string::npos) << msg;
    EXPECT_NE(msg.find("constructor threw: fixture: cannot allocate the policy network"), std::string::npos) << msg;
  }
}

TEST_F(RegistryTest, UnknownNameListsFoldersSearched) {
  try {
    registry_.Resolve("no_such_plugin", LayerKind::kStrategy);
    FAIL() << "no error";
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no strategy plugin named 'no_such_plugin'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(TRACER_PLUGIN_DIR), std::string::npos) << msg;
  }
}

TEST_F(RegistryTest, ExplicitPathWinsOverSearchPath) {
  const PluginDescriptor& d = registry_.Resolve("good_strategy", LayerKind::kStrategy, Fixture("good_strategy"));
  EXPECT_EQ(d.path, fs::weakly_canonical(Fixture("good_strategy")));
}

TEST_F(RegistryTest, EnvironmentPathComesBeforeBuildFolder) {
  ::setenv("TRACER_PLUGIN_PATH", "/tmp/a:/tmp/b", 1);
  const auto path = PluginRegistry::DefaultSearchPath();
  ::unsetenv("TRACER_PLUGIN_PATH");
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path[0], "/tmp/a");
  EXPECT_EQ(path[1], "/tmp/b");
  EXPECT_EQ(path[2], fs::path(TRACER_PLUGIN_DIR));
  EXPECT_EQ(path.back().filename(), "plugins");
}

TEST_F(RegistryTest, CreatedInstanceOutlivesRegistry) {
  LayerPtr<StrategyLayer> s;
  {
    PluginRegistry r{{fs::path(TRACER_PLUGIN_DIR)}};
    r.Resolve("constant", LayerKind::kStrategy);
    s = r.CreateAs<StrategyLayer>("constant");
  }
  // The library stays loaded while the instance lives: calling it is safe.
  const StrategyAction a = s->Act({}, {}, Conditioning::Balanced(), {});
  EXPECT_DOUBLE_EQ(a.v_x_mps, 0.3);
}

TEST_F(RegistryTest, CreateAsRejectsWrongInterface) {
  registry_.Resolve("anchor", LayerKind::kObjective);
  EXPECT_THROW(registry_.CreateAs<StrategyLayer>("anchor"), PluginError);
}

TEST_F(RegistryTest, ListsParametersThroughTheVisitor) {
  registry_.Resolve("constant", LayerKind::kStrategy);
  ParamLister lister;
  registry_.Create("constant")->VisitParams(lister);
  ASSERT_FALSE(lister.entries().empty());
  EXPECT_EQ(lister.entries()[0].path, "v_x_mps");
  EXPECT_EQ(lister.entries()[0].unit, "m/s");
  EXPECT_EQ(lister.entries()[0].value, "0.3");
}

}  // namespace
}  // namespace tracer
