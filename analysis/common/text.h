#pragma once
// Small text renderings shared by the report's outputs: shell words, CSV
// fields and p-values.

#include <array>
#include <string>
#include <string_view>

namespace tracer::analysis {

/// `s` as one POSIX shell word in single quotes: 'it'\''s' for it's. Every
/// character but the quote itself is literal inside single quotes, so the
/// word is safe to paste whatever the path or name holds.
std::string ShellQuote(std::string_view s);

/// A CSV field (RFC 4180): quoted when it holds a comma, quote or newline.
std::string CsvField(std::string_view s);

/// A number for CSV: the shortest round-trip form; empty for NaN/infinity.
std::string CsvNumber(double v);

/// Fixed-point with `decimals` decimals; "—" for NaN or infinity.
std::string FixedOrDash(double v, int decimals);

/// "[0.812, 0.967]": an interval with `decimals` decimals; "—" when either
/// bound is not finite.
std::string FormatBounds(const std::array<double, 2>& ci, int decimals = 3);

/// "[91.20 %, 95.31 %]": a share's interval in percent; "—" when either
/// bound is not finite.
std::string FormatPercentInterval(const std::array<double, 2>& ci);

/// "0.0039", or "1.2e-05" below 0.0001.
std::string FormatP(double p);

}  // namespace tracer::analysis
