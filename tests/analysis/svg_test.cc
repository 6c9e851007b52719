// The report's own SVG writer: escaping, numbers, ticks, label markup.
#include "analysis/common/svg.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tracer::analysis::svg {
namespace {

TEST(SvgTest, EscapesEveryXmlSpecialCharacter) {
  EXPECT_EQ(Escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(Escape("C̄_M"), "C̄_M");  // UTF-8 passes through
}

TEST(SvgTest, NumbersAreCompactAndNeverInvalid) {
  EXPECT_EQ(Num(12.0), "12");
  EXPECT_EQ(Num(0.35), "0.35");
  EXPECT_EQ(Num(-1.204, 2), "-1.2");
  EXPECT_EQ(Num(-0.0001, 2), "0");
  EXPECT_EQ(Num(std::nan(""), 2), "0");
  EXPECT_EQ(Num(INFINITY, 2), "0");
}

TEST(SvgTest, SafeIdKeepsOnlyIdCharacters) {
  EXPECT_EQ(SafeId("rough_1"), "rough_1");
  EXPECT_EQ(SafeId("a b/c\"<"), "a_b_c__");
  EXPECT_EQ(SafeId(""), "_");
}

TEST(SvgTest, NiceTicksAreRoundAndCoverTheRange) {
  // Exactly the decimal values (0.6, not 3 × 0.2 = 0.6000000000000001).
  EXPECT_EQ(NiceTicks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  EXPECT_EQ(NiceTicks(0, 0.35, 4), (std::vector<double>{0, 0.1, 0.2, 0.3}));
  // The step is the smallest of 1, 2, 2.5, 5 × 10^k giving at most `target` intervals.
  EXPECT_EQ(NiceTicks(-0.37, 2.9, 5), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(NiceTicks(-0.37, 2.9, 8), (std::vector<double>{0, 0.5, 1, 1.5, 2, 2.5}));
  const auto [lo, hi] = NiceRange(-0.37, 2.9, 8);
  EXPECT_DOUBLE_EQ(lo, -0.5);
  EXPECT_DOUBLE_EQ(hi, 3.0);
  // A degenerate range still gets an axis around the value.
  const auto [a, b] = NiceRange(0.3, 0.3, 5);
  EXPECT_LT(a, 0.3);
  EXPECT_GT(b, 0.3);
  EXPECT_GE(NiceTicks(0.3, 0.3, 5).size(), 2u);
}

TEST(SvgTest, LinearScaleMapsDomainOntoRange) {
  const LinearScale s{0, 10, 100, 0};  // y axis: up is smaller pixels
  EXPECT_DOUBLE_EQ(s(0), 100);
  EXPECT_DOUBLE_EQ(s(10), 0);
  EXPECT_DOUBLE_EQ(s(2.5), 75);
  EXPECT_DOUBLE_EQ((LinearScale{1, 1, 0, 50})(1), 25);
}

TEST(SvgTest, MarkupBecomesScriptsAndIsRemovedForPlainText) {
  EXPECT_EQ(Plain("C̄_{M} < β^{(i)}"), "C̄_M < β^(i)");
  EXPECT_EQ(RichHtml("C̄_{M} & β^{(i)}"), "C̄<sub>M</sub> &amp; β<sup>(i)</sup>");
  // Sub then text: the text's tspan undoes the shift.
  EXPECT_EQ(RichSvg("C_{M} x"), "C<tspan dy=\"0.4em\" font-size=\"75%\">M</tspan><tspan dy=\"-0.3em\"> x</tspan>");
  EXPECT_EQ(RichSvg("a<b"), "a&lt;b");
  EXPECT_EQ(RichSvg("_{unclosed"), "_{unclosed");
}

TEST(SvgTest, WriterClosesEveryElementAndEscapesAttributes) {
  Writer w(100, 50, "fig-x", "T <1>", "D & d");
  w.Open("g", {{"class", "a\"b"}});
  w.Element("rect", {{"x", 1.234}, {"width", 2.0}}, "tip <i>");
  w.Text(3, 4, "t&");
  const std::string s = w.Finish();
  EXPECT_NE(s.find("<title id=\"fig-x-title\">T &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(s.find("<desc>D &amp; d</desc>"), std::string::npos);
  EXPECT_NE(s.find("<g class=\"a&quot;b\">"), std::string::npos);
  EXPECT_NE(s.find("<rect x=\"1.23\" width=\"2\"><title>tip &lt;i&gt;</title></rect>"), std::string::npos);
  EXPECT_NE(s.find("<text x=\"3\" y=\"4\">t&amp;</text>"), std::string::npos);
  // Finish closed the open <g> before the root.
  EXPECT_EQ(s.substr(s.size() - 12), "</g>\n</svg>\n");
}

}  // namespace
}  // namespace tracer::analysis::svg
