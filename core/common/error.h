#pragma once
// Typed exceptions for bad input. Every message says what went wrong, where
// (file and JSON pointer when known), what was expected and what was found.

#include <stdexcept>
#include <string>
#include <vector>

namespace tracer {

/// Base class of every bad-input error the CLI reports with exit code 1.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One problem found while validating a spec (or any JSON document).
struct ValidationIssue {
  std::string file;      ///< path of the document ("" when built in memory)
  std::string pointer;   ///< JSON pointer, e.g. "/conditions/2/beta"
  std::string expected;  ///< what the schema wanted
  std::string found;     ///< what the document holds
  std::string hint;      ///< optional, e.g. "did you mean 'seed'?"

  /// "FILE: /a/b: expected X, found Y (hint)".
  std::string ToString() const;
};

/// All problems found in one document; thrown only after validation is done.
class ValidationError : public InputError {
 public:
  explicit ValidationError(std::vector<ValidationIssue> issues);
  const std::vector<ValidationIssue>& issues() const { return issues_; }

 private:
  std::vector<ValidationIssue> issues_;
};

/// A plugin file that cannot be loaded; names the file, field, expected, actual.
class PluginError : public InputError {
 public:
  using InputError::InputError;
};

/// A result database that cannot be used (newer schema, not a database, ...).
class StoreError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace tracer
