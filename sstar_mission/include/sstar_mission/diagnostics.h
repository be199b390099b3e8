// Compiler diagnostics: `file:line:col: error: ...`, the source line and a
// caret under the spot, with notes ("to match this '{' at line 3"). All
// independent problems of a file are collected in one run.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sstar_mission/source.h"

namespace sstar::mission {

enum class Severity : uint8_t { Error = 0, Warning = 1, Note = 2 };  // as sstar_msgs/Diagnostic

const char* severityName(Severity s);

struct Diagnostic {
  Severity severity = Severity::Error;
  Span span;
  std::string message;
  std::vector<Diagnostic> notes;  ///< attached notes (severity Note)
};

class Diagnostics {
 public:
  explicit Diagnostics(const SourceFile& source, size_t max_errors = 100);

  /// Adds a diagnostic and returns it, so notes can be attached. Past
  /// max_errors errors, further errors are counted but not stored, and one
  /// "too many errors" error stands in for them.
  Diagnostic& error(Span span, std::string message);
  Diagnostic& warning(Span span, std::string message);
  static void note(Diagnostic& to, Span span, std::string message);

  /// Adds what `other` (of the same source, with at least this max_errors)
  /// reported, in its order, as if it had been reported here: the stored
  /// diagnostics with their notes, and the count of the errors past its limit.
  void append(const Diagnostics& other);

  const std::vector<Diagnostic>& all() const { return items_; }
  size_t maxErrors() const { return max_errors_; }
  size_t errorCount() const { return errors_; }
  bool hasErrors() const { return errors_ > 0; }
  const SourceFile& source() const { return source_; }

  /// Renders every diagnostic in the form editors parse:
  ///   mission.sstar:3:12: error: expected ';' after 'take snapshot()'
  ///       take snapshot() turn camera (45);
  ///                      ^
  void render(std::ostream& os) const;
  std::string rendered() const;

 private:
  void renderOne(std::ostream& os, const Diagnostic& d) const;
  const SourceFile& source_;
  size_t max_errors_;
  size_t errors_ = 0;
  std::vector<Diagnostic> items_;
  Diagnostic overflow_;
};

/// The candidate closest to `name` when it is close enough to be a likely
/// typo (optimal string alignment distance, case-insensitive, at most a
/// third of the name's length); empty otherwise.
std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace sstar::mission
