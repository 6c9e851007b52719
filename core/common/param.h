#pragma once
// One visitor per plugin (and per spec object such as a terrain context)
// walks every tunable. The same walk drives JSON parsing with unknown-key
// rejection and range checks, the `tracer plugins` listing, and the SQLite
// `param` rows, so the three can never disagree.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace tracer {

/// Static description of one tunable. The default is the field's value at
/// the time it is visited (objects initialise members to their defaults).
struct ParamSpec {
  std::string name{};       ///< JSON key
  std::string unit{};       ///< SI unit ("m", "m/s", "1" for dimensionless, "" for none)
  std::string description{};  ///< one line
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive
  double max = std::numeric_limits<double>::infinity();   ///< inclusive
  bool required = false;    ///< must appear in the document
};

/// Visitor over the parameters of one object. A visitor may read the value
/// (describe, record) or write it (parse). Nested objects are visited inside
/// BeginGroup/EndGroup so that JSON paths nest too.
class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;

  virtual void Visit(const ParamSpec& spec, double& value) = 0;
  virtual void Visit(const ParamSpec& spec, std::int64_t& value) = 0;
  virtual void Visit(const ParamSpec& spec, bool& value) = 0;
  /// `choices` empty = any string; otherwise value must be one of them.
  virtual void Visit(const ParamSpec& spec, std::string& value,
                     const std::vector<std::string>& choices) = 0;
  /// Fixed-length real vector (each element checked against min/max).
  virtual void Visit(const ParamSpec& spec, std::vector<double>& value, std::size_t length) = 0;
  /// Three non-negative weights summing to one (β or η).
  virtual void VisitSimplex3(const ParamSpec& spec, std::array<double, 3>& value) = 0;

  /// Nested object `name` (e.g. "terrain"); visits inside go under /name/.
  virtual void BeginGroup(const std::string& name, const std::string& description) = 0;
  virtual void EndGroup() = 0;
};

}  // namespace tracer
