#pragma once
// The per-field checks the JSON reader makes (range, choices, lengths,
// array sizes), for an object built in code rather than read from JSON: a
// ParamVisitor that reads every visited value and reports what is out of
// its declared range, each issue at its JSON pointer under a base.

#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/param.h"

namespace tracer {

/// Collects issues with pointers under one base.
class IssueSink {
 public:
  IssueSink(const std::string& file, const std::string& base, std::vector<ValidationIssue>* issues)
      : file_(file), base_(base), issues_(issues) {}
  void Add(const std::string& relative_pointer, std::string expected, std::string found, std::string hint = {}) {
    issues_->push_back(
        ValidationIssue{file_, base_ + relative_pointer, std::move(expected), std::move(found), std::move(hint)});
  }

 private:
  const std::string& file_;
  const std::string& base_;
  std::vector<ValidationIssue>* issues_;
};

/// Checks every visited value against its declared range and choices.
/// Inside an object array a NaN member counts as "not given" unless it is
/// required.
class RangeChecker final : public ParamVisitor {
 public:
  explicit RangeChecker(IssueSink* sink) : sink_(sink) {}

  void Visit(const ParamSpec& s, double& v) override;
  void Visit(const ParamSpec& s, std::int64_t& v) override;
  void Visit(const ParamSpec&, bool&) override {}
  void Visit(const ParamSpec& s, std::string& v, const std::vector<std::string>& choices) override;
  void Visit(const ParamSpec& s, std::vector<double>& v, std::size_t length) override;
  void VisitSimplex3(const ParamSpec&, std::array<double, 3>&) override {}
  void Visit(const ParamSpec& s, std::optional<double>& v) override;
  void BeginGroup(const std::string& name, const std::string&) override { prefix_.push_back(name); }
  void EndGroup() override { prefix_.pop_back(); }
  void VisitObjectArray(const ParamSpec& s, ParamObjectArray& items) override;

 private:
  std::string Pointer(const std::string& key) const;
  static std::string RangeText(const ParamSpec& s);
  IssueSink* sink_;
  std::vector<std::string> prefix_;
  int in_array_ = 0;
};

}  // namespace tracer
