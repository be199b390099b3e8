#include "sstar_mission/diagnostics.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace sstar::mission {

const char* severityName(Severity s) {
  switch (s) {
    case Severity::Error:
      return "error";
    case Severity::Warning:
      return "warning";
    case Severity::Note:
      return "note";
  }
  return "?";
}

Diagnostics::Diagnostics(const SourceFile& source, size_t max_errors)
    : source_(source), max_errors_(max_errors == 0 ? 1 : max_errors) {}

Diagnostic& Diagnostics::error(Span span, std::string message) {
  ++errors_;
  if (errors_ > max_errors_) {
    // Stored once, as the last item, when the limit is first passed.
    if (errors_ == max_errors_ + 1) {
      items_.push_back(
          Diagnostic{Severity::Error,
                     span,
                     "too many errors (" + std::to_string(max_errors_) + "); stopping here",
                     {}});
    }
    overflow_ = Diagnostic{Severity::Error, span, std::move(message), {}};
    return overflow_;
  }
  items_.push_back(Diagnostic{Severity::Error, span, std::move(message), {}});
  return items_.back();
}

Diagnostic& Diagnostics::warning(Span span, std::string message) {
  if (errors_ > max_errors_) {
    overflow_ = Diagnostic{Severity::Warning, span, std::move(message), {}};
    return overflow_;
  }
  items_.push_back(Diagnostic{Severity::Warning, span, std::move(message), {}});
  return items_.back();
}

void Diagnostics::append(const Diagnostics& other) {
  const bool overflowed = other.errors_ > other.max_errors_;
  // Past its limit, `other` ends with its "too many errors" stand-in, which
  // carries the span of the first error it did not keep.
  const size_t stored = other.items_.size() - (overflowed ? 1 : 0);
  for (size_t i = 0; i < stored; ++i) {
    const Diagnostic& d = other.items_[i];
    Diagnostic& added =
        d.severity == Severity::Error ? error(d.span, d.message) : warning(d.span, d.message);
    added.notes = d.notes;
  }
  if (!overflowed) return;
  error(other.items_.back().span, std::string());
  // This one is past its own limit by now (it has at most other's): the rest
  // are only counted.
  errors_ += other.errors_ - other.max_errors_ - 1;
}

void Diagnostics::note(Diagnostic& to, Span span, std::string message) {
  to.notes.push_back(Diagnostic{Severity::Note, span, std::move(message), {}});
}

void Diagnostics::renderOne(std::ostream& os, const Diagnostic& d) const {
  LineCol lc = source_.lineCol(d.span.begin);
  os << source_.name() << ":" << lc.line << ":" << lc.column << ": " << severityName(d.severity)
     << ": " << d.message << "\n";
  std::string_view line = source_.line(lc.line);
  os << "    " << line << "\n    ";
  // Keep tabs so the caret lines up under the spot.
  for (uint32_t i = 1; i < lc.column && i <= line.size(); ++i)
    os << (line[i - 1] == '\t' ? '\t' : ' ');
  os << '^';
  uint32_t width = d.span.end > d.span.begin ? d.span.end - d.span.begin : 1;
  uint32_t room = line.size() >= lc.column ? static_cast<uint32_t>(line.size()) - lc.column + 1 : 1;
  for (uint32_t i = 1; i < std::min(width, room); ++i) os << '~';
  os << "\n";
  for (const auto& n : d.notes) renderOne(os, n);
}

void Diagnostics::render(std::ostream& os) const {
  for (const auto& d : items_) renderOne(os, d);
}

std::string Diagnostics::rendered() const {
  std::ostringstream os;
  render(os);
  return os.str();
}

namespace {
size_t distance(const std::string& a, const std::string& b) {
  // Optimal string alignment (Damerau-Levenshtein without repeated edits).
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (size_t j = 0; j <= m; ++j) d[0][j] = j;
  auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}
}  // namespace

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
  if (name.empty() || name.size() > 256) return {};
  size_t limit = std::max<size_t>(1, name.size() / 3);
  std::string best;
  size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    if (c == name || c.size() > 256) continue;
    size_t lengths = c.size() > name.size() ? c.size() - name.size() : name.size() - c.size();
    if (lengths > limit) continue;
    size_t d = distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best_d <= limit ? best : std::string();
}

}  // namespace sstar::mission
