#pragma once
// Small text renderings shared by the report's outputs: shell words, CSV
// fields and p-values.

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

/// "0.0039", or "1.2e-05" below 0.0001.
std::string FormatP(double p);

}  // namespace tracer::analysis
