#include <gtest/gtest.h>

#include <cmath>

#include "core/common/check.h"
#include "core/common/error.h"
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

}  // namespace
}  // namespace tracer
