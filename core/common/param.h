#pragma once
// One visitor per plugin (and per spec object such as a terrain context)
// walks every tunable. The same walk drives JSON parsing with unknown-key
// rejection and range checks, the `tracer plugins` listing, and the SQLite
// `param` rows, so the three can never disagree.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace tracer {

/// Tolerance of the simplex check on a sum of weights.
inline constexpr double kSimplexTolerance = 1e-6;
/// Empty when `w` is three non-negative finite weights summing to one
/// (±kSimplexTolerance), else a description of why not. The one check
/// behind VisitSimplex3 and the η/β types (core/layers/messages.h).
std::string SimplexViolation(const std::array<double, 3>& w);

/// Static description of one tunable. The default is the field's value at
/// the time it is visited (objects initialise members to their defaults).
struct ParamSpec {
  std::string name{};       ///< JSON key
  std::string unit{};       ///< SI unit ("m", "m/s", "1" for dimensionless, "" for none)
  std::string description{};  ///< one line
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive
  double max = std::numeric_limits<double>::infinity();   ///< inclusive
  bool required = false;    ///< must appear in the document
  /// A string naming a file the layer reads, relative to the spec's folder:
  /// the JSON reader checks that it is a regular file of at most
  /// kMaxInputFileBytes (so a FIFO or a device never blocks validation), and
  /// its contents are part of the experiment's identity (a changed file is
  /// a changed experiment).
  bool file = false;
};

/// Size cap of every file a spec references (robot, policy, command, model).
inline constexpr std::uintmax_t kMaxInputFileBytes = 64ull << 20;

class ParamVisitor;

/// An array of nested objects as ParamVisitor::VisitObjectArray sees it
/// (e.g. the ground patches of a terrain context). ParamObjectVector adapts
/// a std::vector<T> whose T has `void VisitParams(ParamVisitor&)`.
class ParamObjectArray {
 public:
  virtual ~ParamObjectArray() = default;
  virtual std::size_t size() const = 0;
  /// Replaces the contents with `n` default-constructed elements (a reader
  /// calls this, then visits each element to fill it in).
  virtual void Reset(std::size_t n) = 0;
  /// Walks element `i` (< size()) with `v`.
  virtual void VisitElement(std::size_t i, ParamVisitor& v) = 0;
  /// Walks a default-constructed element: the element schema and its
  /// defaults, for listings (the array itself may be empty).
  virtual void VisitPrototype(ParamVisitor& v) const = 0;
};

template <class T>
class ParamObjectVector final : public ParamObjectArray {
 public:
  explicit ParamObjectVector(std::vector<T>& items) : items_(items) {}
  std::size_t size() const override { return items_.size(); }
  void Reset(std::size_t n) override { items_.assign(n, T{}); }
  void VisitElement(std::size_t i, ParamVisitor& v) override { items_.at(i).VisitParams(v); }
  void VisitPrototype(ParamVisitor& v) const override {
    T prototype{};
    prototype.VisitParams(v);
  }

 private:
  std::vector<T>& items_;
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

  /// Array of nested objects `spec.name` (JSON: an array of objects; element
  /// i's keys live under /name/i/). spec.min and spec.max bound the number of
  /// elements; unit and required mean what they mean for a scalar. Declared
  /// last so that the vtable slots of the members above stay where plugins
  /// built against the previous header expect them.
  virtual void VisitObjectArray(const ParamSpec& spec, ParamObjectArray& items) = 0;

  /// An optional number: absent (or null in JSON) means "not set", which a
  /// plugin treats as "leave it to whoever comes next" (an optional
  /// component of Θ the Execution holds at its nominal). Present values are
  /// range-checked like a double. Declared after VisitObjectArray for the
  /// same reason.
  virtual void Visit(const ParamSpec& spec, std::optional<double>& value) = 0;

  /// VisitObjectArray for a std::vector of visitable objects.
  template <class T>
  void VisitObjects(const ParamSpec& spec, std::vector<T>& items) {
    ParamObjectVector<T> array(items);
    VisitObjectArray(spec, array);
  }
};

}  // namespace tracer
