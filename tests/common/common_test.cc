#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/output_file.h"
#include "core/common/param_list.h"
#include "core/common/sha256.h"
#include "core/layers/messages.h"

namespace tracer {
namespace {

// FIPS 180-4 / NIST example vectors.
TEST(Sha256Test, MatchesNistVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(SimplexTest, AcceptsPaperAnchors) {
  EXPECT_NO_THROW(Conditioning({0.70, 0.15, 0.15}));
  EXPECT_NO_THROW(Conditioning({1.0 / 3, 1.0 / 3, 1.0 / 3}));
  EXPECT_NO_THROW(Preference({0.0, 0.0, 1.0}));
}

TEST(SimplexTest, RejectsNegativeWeightNamingTheType) {
  try {
    Conditioning({1.2, -0.2, 0.0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("conditioning beta"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("negative weight -0.2"), std::string::npos) << e.what();
  }
}

TEST(SimplexTest, RejectsWrongSumAndNaN) {
  EXPECT_THROW(Preference({0.5, 0.5, 0.5}), InputError);
  EXPECT_THROW(Preference({NAN, 0.5, 0.5}), InputError);
  EXPECT_NE(SimplexWeights::Violation({0.5, 0.5, 0.5}).find("summing to 1.5"), std::string::npos);
}

TEST(CheckTest, ThrowsInvariantErrorWithMessageInRelease) {
  try {
    TRACER_CHECK_MSG(1 + 1 == 3, "arithmetic " << 42);
    FAIL();
  } catch (const InvariantError& e) {
    EXPECT_NE(std::string(e.what()).find("1 + 1 == 3"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("arithmetic 42"), std::string::npos);
  }
}

TEST(StrategyActionTest, DetectsNonFiniteOptionalField) {
  StrategyAction a;
  EXPECT_TRUE(a.IsFinite());
  a.duty_factor = INFINITY;
  EXPECT_FALSE(a.IsFinite());
}

TEST(ValidationIssueTest, FormatsFilePointerExpectedFound) {
  ValidationIssue i{"spec.json", "/a/0", "a number", "string \"x\"", "did you mean 'b'?"};
  EXPECT_EQ(i.ToString(), "spec.json: /a/0: expected a number, found string \"x\" (did you mean 'b'?)");
}

TEST(FormatRealTest, RoundTripsShortest) {
  EXPECT_EQ(FormatReal(0.1), "0.1");
  EXPECT_EQ(FormatReal(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(FormatReal(NAN), "null");
}

/// An element type with every kind of parameter, a nested group included.
struct Waypoint {
  std::string label = "a \"quoted\" label";
  double x_m = 1.5;
  std::int64_t count = 3;
  bool flag = true;
  std::vector<double> v{0.25, -1.0};
  double g_m = 2.0;
  void VisitParams(ParamVisitor& v) {
    v.Visit({.name = "label", .description = "label"}, label, {});
    v.Visit({.name = "x_m", .unit = "m", .description = "x"}, x_m);
    v.Visit({.name = "count", .unit = "1", .description = "count"}, count);
    v.Visit({.name = "flag", .description = "flag"}, flag);
    v.Visit({.name = "v", .unit = "m", .description = "v"}, this->v, 2);
    v.BeginGroup("inner", "nested");
    v.Visit({.name = "g_m", .unit = "m", .description = "g"}, g_m);
    v.EndGroup();
  }
};

TEST(ParamListerTest, ListsAnObjectArrayAsOneJsonEntryWithTheElementSchema) {
  std::vector<Waypoint> points(2);
  points[1].x_m = NAN;  // listed as null
  points[1].label = "b";
  double scalar = 4.0;
  ParamLister lister;
  lister.BeginGroup("route", "");
  lister.VisitObjects({.name = "points", .description = "waypoints", .min = 0, .max = 8}, points);
  lister.EndGroup();
  lister.Visit({.name = "after", .unit = "m", .description = "after"}, scalar);
  ASSERT_EQ(lister.entries().size(), 2u);
  const ParamEntry& e = lister.entries()[0];
  EXPECT_EQ(e.path, "route/points");
  EXPECT_EQ(e.type, "object[]");
  EXPECT_EQ(e.value,
            "[{\"label\":\"a \\\"quoted\\\" label\",\"x_m\":1.5,\"count\":3,\"flag\":true,\"v\":[0.25,-1],"
            "\"inner\":{\"g_m\":2}},"
            "{\"label\":\"b\",\"x_m\":null,\"count\":3,\"flag\":true,\"v\":[0.25,-1],\"inner\":{\"g_m\":2}}]");
  EXPECT_TRUE(e.has_range);
  EXPECT_EQ(e.max, 8.0);
  ASSERT_EQ(e.fields.size(), 6u);
  EXPECT_EQ(e.fields[1].path, "x_m");
  EXPECT_EQ(e.fields[1].value, "1.5");  // a new element's default
  EXPECT_EQ(e.fields[5].path, "inner/g_m");
  EXPECT_EQ(lister.entries()[1].path, "after");  // the group closed properly
  // An empty array is listed too, with its schema.
  std::vector<Waypoint> none;
  ParamLister empty;
  empty.VisitObjects({.name = "points", .description = "waypoints"}, none);
  ASSERT_EQ(empty.entries().size(), 1u);
  EXPECT_EQ(empty.entries()[0].value, "[]");
  EXPECT_EQ(empty.entries()[0].fields.size(), 6u);
}

}  // namespace
}  // namespace tracer

// ---- output files (core/common/output_file.h) -------------------------------

namespace tracer::output_file_tests {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tracer_output_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(OutputFileTest, AWriteThatFailsHalfWayLeavesThePreviousFileWhole) {
  // A file size limit makes write(2) fail with EFBIG after 1 kB, as a full
  // disk makes it fail with ENOSPC: the old model must survive, and no
  // temporary may be left beside it.
  const fs::path d = Scratch("full");
  const fs::path model = d / "model.json";
  const std::string old_model(3000, 'o');
  std::ofstream(model) << old_model;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1024, 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      WriteFileAtomically(model, std::string(1 << 20, 'n'), "the model");
    } catch (const InputError& e) {
      _exit(std::string(e.what()).find("cannot write the model: File too large") != std::string::npos ? 0 : 2);
    }
    _exit(3);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the failed write must throw InputError with the system's reason";
  EXPECT_EQ(Read(model), old_model);
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1) << "a temporary was left behind";
  WriteFileAtomically(model, "new", "the model");
  EXPECT_EQ(Read(model), "new");
  fs::remove_all(d);
}

TEST(OutputFileTest, AnOutputNamingAnInputOrAnotherKindOfFileIsRefused) {
  const fs::path d = Scratch("rules");
  std::ofstream(d / "train.sqlite") << "SQLite format 3";
  std::ofstream(d / "notes.txt") << "notes";
  std::ofstream(d / "model.json") << R"({"format": "tracer-interaction-model-1"})";
  const OutputRule rule{"the model", {d / "train.sqlite"}, [](const fs::path& p) {
                          return JsonFormatProblem(p, "tracer-interaction-model-1");
                        }};
  auto refusal = [&](const fs::path& p) {
    try {
      CheckOutputFile(p, rule);
      return std::string();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(refusal(d / "sub/../train.sqlite").find("it is an input of this command"), std::string::npos);
  EXPECT_NE(refusal(d / "notes.txt").find("it holds another kind of file (not JSON)"), std::string::npos);
  EXPECT_NE(refusal(d).find("a directory, not a regular file"), std::string::npos);
  EXPECT_EQ(refusal(d / "model.json"), "");  // its own kind: replaced
  EXPECT_EQ(refusal(d / "new.json"), "");    // new
  fs::remove_all(d);
}

TEST(OutputFileTest, WritingUnderAFolderNeverFollowsALinkBelowIt) {
  const fs::path d = Scratch("links");
  fs::create_directories(d / "out");
  fs::create_directories(d / "elsewhere");
  std::ofstream(d / "victim.txt") << "keep";
  fs::create_symlink(d / "elsewhere", d / "out/replay");
  fs::create_symlink(d / "victim.txt", d / "out/index.html");
  EXPECT_THROW(WriteFileUnder(d / "out", "replay/x/index.html", "page", "the page"), InputError);
  EXPECT_THROW(WriteFileUnder(d / "out", "index.html", "page", "the page"), InputError);
  EXPECT_THROW(WriteFileUnder(d / "out", "../escape.html", "page", "the page"), InputError);
  EXPECT_TRUE(fs::is_empty(d / "elsewhere"));
  EXPECT_EQ(Read(d / "victim.txt"), "keep");
  WriteFileUnder(d / "out", "a/b/index.html", "page", "the page");
  EXPECT_EQ(Read(d / "out/a/b/index.html"), "page");
  fs::remove_all(d);
}

}  // namespace tracer::output_file_tests
