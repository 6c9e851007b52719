#pragma once
// A minimal SVG writer for the report's figures: elements with attributes,
// escaped text, compact numbers, linear scales and "nice" axis ticks. No
// external library; the output is plain SVG 1.1 that renders inline in HTML
// and as a standalone .svg file alike.

#include <string>
#include <string_view>
#include <vector>

namespace tracer::analysis::svg {

/// Escapes &, <, >, " and ' for XML text and attribute values.
std::string Escape(std::string_view text);

/// Shortest fixed-point rendering with at most `decimals` decimals, trailing
/// zeros dropped ("12", "0.35", "-1.2"). Non-finite values render as "0" so
/// that a NaN can never produce invalid SVG (callers skip NaN data first).
std::string Num(double v, int decimals = 2);

/// Labels may carry a small markup: "_{...}" for a subscript and "^{...}" for
/// a superscript (not nested), e.g. "C̄_{M}" or "β^{(i)}".
/// As SVG <tspan>s, escaped.
std::string RichSvg(std::string_view text);
/// As HTML <sub>/<sup>, escaped.
std::string RichHtml(std::string_view text);
/// Markup removed ("C̄_{M}" → "C̄_M"), not escaped: for <title>, <desc>, CSV.
std::string Plain(std::string_view text);

/// Approximate rendered width of `text` (with markup) in a DejaVu-Sans-like
/// font of `font_px`: for laying out legends without a font engine.
double TextWidth(std::string_view text, double font_px = 12);

/// Restricts `name` to [A-Za-z0-9_-] (others become '_'), for ids and file names.
std::string SafeId(std::string_view name);

/// One attribute; numbers are formatted with Num().
struct Attr {
  Attr(std::string n, std::string v) : name(std::move(n)), value(std::move(v)) {}
  Attr(std::string n, const char* v) : name(std::move(n)), value(v) {}
  Attr(std::string n, double v, int decimals = 2) : name(std::move(n)), value(Num(v, decimals)) {}
  std::string name, value;
};
using Attrs = std::vector<Attr>;

/// Builds one <svg> document. Element ids inside a figure should carry the
/// figure id as prefix, because several figures share one HTML page.
class Writer {
 public:
  /// Root element of `width_px` x `height_px` user units with a viewBox of the
  /// same size; `id` goes on the root, `title` and `description` (markup
  /// removed) become its accessible <title> and <desc>.
  Writer(double width_px, double height_px, std::string_view id, std::string_view title,
         std::string_view description);

  /// <tag attrs> ... until the matching Close().
  void Open(std::string_view tag, const Attrs& attrs = {});
  void Close();
  /// <tag attrs/>; with a non-empty tooltip, <tag attrs><title>tooltip</title></tag>
  /// (markup removed).
  void Element(std::string_view tag, const Attrs& attrs, std::string_view tooltip = {});
  /// <text x y attrs>text</text>: escaped, with the RichSvg markup.
  void Text(double x, double y, std::string_view text, const Attrs& attrs = {});
  /// Raw, already valid SVG (e.g. <defs> patterns).
  void Raw(std::string_view svg);

  /// Closes every open element and returns the document.
  std::string Finish();

 private:
  std::string out_;
  std::vector<std::string> open_;
};

/// Maps [d0, d1] onto [r0, r1]; a zero-width domain maps to the range's middle.
struct LinearScale {
  double d0 = 0, d1 = 1, r0 = 0, r1 = 1;
  double operator()(double v) const;
};

/// About `target` round tick values (1, 2, 2.5, 5 × 10^k steps) covering
/// [lo, hi]; lo == hi gives ticks around that value.
std::vector<double> NiceTicks(double lo, double hi, int target = 5);

/// The range [lo, hi] widened to the outermost NiceTicks values.
std::pair<double, double> NiceRange(double lo, double hi, int target = 5);

/// "#rrggbb" from components in [0, 1] (clamped).
std::string Rgb(double r, double g, double b);

}  // namespace tracer::analysis::svg
