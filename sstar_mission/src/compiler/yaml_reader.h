// The reader of the project's YAML formats (the catalog's manifest and
// symbol files, docs/catalog.md; network files, docs/network_file.md), on
// yaml-cpp. yaml-cpp gives every node a Mark (byte offset, line, column), so
// problems are reported like the compiler's own: file:line:col with a caret.
// Nothing here throws: a YAML syntax error becomes one diagnostic (yaml-cpp
// cannot go on after one), every other problem is collected, and a file
// whose aliases expand past a node budget is cut short with one error.
// Internal to the compiler library.
#pragma once

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sstar_mission/diagnostics.h"
#include "sstar_mission/lexer.h"
#include "sstar_mission/source.h"

namespace sstar::mission::yaml_reader {

inline constexpr size_t kMaxFileBytes = 16u << 20;
inline constexpr size_t kMaxNameLength = 256;
// Aliases let a small file name the same big list many times over; the
// reader visits at most this many nodes, so such a file cannot hang it.
inline constexpr size_t kMaxNodes = 1u << 18;

inline std::string joinQuoted(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += "'" + n + "'";
  }
  return out.empty() ? "none" : out;
}

inline std::string suggestion(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best = didYouMean(name, candidates);
  return best.empty() ? std::string() : "; did you mean '" + best + "'?";
}

// ---------------------------------------------------------------------------
// Positions and node descriptions.

class Reader {
 public:
  Reader(const SourceFile& file, Diagnostics& diags) : file_(file), diags_(diags) {}

  const SourceFile& file() const { return file_; }
  Diagnostics& diags() { return diags_; }

  /// Where `n` is written: a scalar's whole text (quotes included), else the
  /// first character of the node. Null nodes and nodes without a mark (their
  /// mark is the next token's, often on another line) get `fallback`.
  Span span(const YAML::Node& n, Span fallback) const {
    if (!n.IsDefined() || n.IsNull()) return fallback;
    const YAML::Mark m = n.Mark();
    const std::string& text = file_.text();
    if (m.is_null() || m.pos < 0 || static_cast<size_t>(m.pos) > text.size()) return fallback;
    const uint32_t b = static_cast<uint32_t>(m.pos);
    if (!n.IsScalar() || b >= text.size()) return Span::at(b);
    const std::string& s = n.Scalar();
    const char open = text[b];
    if ((open == '"' || open == '\'') && n.Tag() == "!") {
      for (size_t i = b + 1; i < text.size() && text[i] != '\n'; ++i) {
        if (open == '"' && text[i] == '\\') {
          ++i;
        } else if (text[i] == open) {
          if (open == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
            ++i;  // '' is an escaped quote
            continue;
          }
          return Span{b, static_cast<uint32_t>(i + 1)};
        }
      }
      return Span::at(b);
    }
    if (!s.empty() && s.find('\n') == std::string::npos && text.compare(b, s.size(), s) == 0) {
      return Span{b, static_cast<uint32_t>(b + s.size())};
    }
    return Span::at(b);
  }

  /// "nothing", "a list", "a map" or the quoted text, for "found ..." messages.
  static std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    std::string s = n.Scalar();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return (n.Tag() == "!" ? "the string '" : "'") + s + "'";
  }

  /// Counts a visited node; false (after one error) once the budget is spent.
  bool visit(Span where) {
    if (nodes_ < kMaxNodes) {
      ++nodes_;
      return true;
    }
    if (!exhausted_) {
      exhausted_ = true;
      diags_.error(where, "the file is too complex (more than " + std::to_string(kMaxNodes) +
                              " nodes once its aliases are expanded); stopping here");
    }
    return false;
  }
  bool exhausted() const { return exhausted_; }

 private:
  const SourceFile& file_;
  Diagnostics& diags_;
  size_t nodes_ = 0;
  bool exhausted_ = false;
};

// ---------------------------------------------------------------------------
// A YAML map checked against the keys it may have, with typed accessors that
// report wrong types. `ok()` is false once anything about it was wrong, so
// callers can leave out entries with problems of their own.

class MapView {
 public:
  MapView(Reader& r, const YAML::Node& node, Span where, std::string what,
          std::vector<std::string> keys)
      : r_(r), where_(r.span(node, where)), what_(std::move(what)) {
    if (!node.IsMap()) {
      fail(where_,
           what_ + " must be a map of keys (such as 'name: ...'), found " + Reader::describe(node));
      is_map_ = false;
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      const Span key_span = r_.span(key, where_);
      if (!r_.visit(key_span)) {
        ok_ = false;
        return;
      }
      if (!key.IsScalar()) {
        fail(key_span,
             "a key in " + what_ + " must be a plain name, found " + Reader::describe(key));
        continue;
      }
      const std::string& k = key.Scalar();
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        std::string hint = suggestion(k, keys);
        fail(key_span, "unknown key '" + k + "' in " + what_ +
                           (hint.empty() ? " (its keys: " + joinQuoted(keys) + ")" : hint));
        continue;
      }
      auto [pos, fresh] = entries_.emplace(k, Entry{value, key_span, r_.span(value, key_span)});
      if (!fresh) {
        Diagnostic& d = r_.diags().error(key_span, "key '" + k + "' appears twice in " + what_);
        Diagnostics::note(d, pos->second.key_span, "first given here");
        ok_ = false;
      }
    }
  }

  bool isMap() const { return is_map_; }
  bool ok() const { return ok_ && is_map_; }
  void fail(Span at, std::string message) {
    // Past the node budget the views are cut short; what they lack is not
    // the file's fault.
    if (!r_.exhausted()) r_.diags().error(at, std::move(message));
    ok_ = false;
  }
  /// Marks the entry as having a problem reported elsewhere.
  void spoil() { ok_ = false; }
  Span where() const { return where_; }
  const std::string& what() const { return what_; }

  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  Span keySpan(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? where_ : it->second.key_span;
  }
  Span valueSpan(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? where_ : it->second.value_span;
  }

  /// The value of `key` as it is, or null if absent.
  const YAML::Node* node(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second.value;
  }
  /// The keys given, sorted.
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.first);
    return out;
  }

  /// A required key: reports its absence.
  bool require(const std::string& key) {
    if (has(key) || !is_map_) return has(key);
    fail(where_, what_ + " needs a '" + key + "'");
    return false;
  }

  /// A scalar as text. Null is "nothing" (an error) except where
  /// `null_is_empty` (descriptions).
  std::optional<std::string> string(const std::string& key, bool null_is_empty = false) {
    auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    const YAML::Node& v = it->second.value;
    if (v.IsNull() && null_is_empty) return std::string();
    if (!v.IsScalar()) {
      fail(it->second.value_span, "'" + key + "' must be text, found " + Reader::describe(v));
      return std::nullopt;
    }
    return v.Scalar();
  }

  /// A non-empty name that a mission can write as one word (what the lexer
  /// reads as a name: letters, digits, '_', not a keyword).
  std::optional<std::string> name(const std::string& key, bool required) {
    if (required && !require(key)) return std::nullopt;
    std::optional<std::string> s = string(key);
    if (!s) return std::nullopt;
    const Span at = valueSpan(key);
    if (s->empty()) {
      fail(at, "'" + key + "' must not be empty");
      return std::nullopt;
    }
    if (s->size() > kMaxNameLength) {
      fail(at, "'" + key + "' is longer than " + std::to_string(kMaxNameLength) + " characters");
      return std::nullopt;
    }
    SourceFile probe("name", *s);
    Diagnostics quiet(probe, 1);
    std::vector<Token> tokens = lex(probe, quiet);
    const bool one = !quiet.hasErrors() && tokens.size() == 2 && tokens[0].text == *s;
    if (one && tokens[0].kind == TokenKind::Identifier) return s;
    if (one && tokens[0].kind != TokenKind::Number) {
      fail(at, "'" + *s + "' is a keyword of the mission language and cannot be a name");
    } else {
      fail(at, "'" + *s +
                   "' is not a name a mission can write (a letter or '_', then letters, digits "
                   "and '_')");
    }
    return std::nullopt;
  }

  std::optional<bool> boolean(const std::string& key) {
    auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    const YAML::Node& v = it->second.value;
    if (v.IsScalar() && v.Tag() != "!") {
      const std::string& s = v.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    fail(it->second.value_span,
         "'" + key + "' must be true or false, found " + Reader::describe(v));
    return std::nullopt;
  }

  /// A finite plain number (a quoted one is text in YAML, and is refused).
  std::optional<double> number(const std::string& key, const char* unit_hint = "") {
    auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    const YAML::Node& v = it->second.value;
    if (v.IsScalar() && v.Tag() != "!") {
      std::string_view s = v.Scalar();
      if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);  // from_chars takes no '+'
      double d = 0;
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
      if (ec == std::errc() && end == s.data() + s.size() && std::isfinite(d) && !s.empty()) {
        return d;
      }
    }
    fail(it->second.value_span,
         "'" + key + "' must be a number" + unit_hint + ", found " + Reader::describe(v));
    return std::nullopt;
  }

  /// One of `choices`; reports an unknown word with a suggestion.
  template <class T>
  std::optional<T> choice(const std::string& key,
                          const std::vector<std::pair<std::string, T>>& choices) {
    std::optional<std::string> s = string(key);
    if (!s) return std::nullopt;
    std::vector<std::string> words;
    for (const auto& [word, value] : choices) {
      if (*s == word) return value;
      words.push_back(word);
    }
    std::string hint = suggestion(*s, words);
    fail(valueSpan(key), "unknown " + key + " '" + *s + "'" +
                             (hint.empty() ? " (one of " + joinQuoted(words) + ")" : hint));
    return std::nullopt;
  }

  /// Whether some list() was not a list, or was cut short.
  bool listFailed() const { return list_failed_; }

  /// The items of a list with their positions; absent or null = no items.
  std::vector<std::pair<YAML::Node, Span>> list(const std::string& key) {
    std::vector<std::pair<YAML::Node, Span>> items;
    auto it = entries_.find(key);
    if (it == entries_.end() || it->second.value.IsNull()) return items;
    const YAML::Node& v = it->second.value;
    if (!v.IsSequence()) {
      list_failed_ = true;
      fail(it->second.value_span,
           "'" + key + "' must be a list ('- ...' lines or [a, b]), found " + Reader::describe(v));
      return items;
    }
    for (const YAML::Node& item : v) {
      Span at = r_.span(item, it->second.value_span);
      if (!r_.visit(at)) {
        ok_ = false;
        list_failed_ = true;
        break;
      }
      items.emplace_back(item, at);
    }
    return items;
  }

 private:
  struct Entry {
    YAML::Node value;
    Span key_span;
    Span value_span;
  };
  Reader& r_;
  Span where_;
  std::string what_;
  bool is_map_ = true;
  bool ok_ = true;
  bool list_failed_ = false;
  std::map<std::string, Entry> entries_;
};

/// Counts documents and where they start, for loadDocument.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<int> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark.pos); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

inline Span markSpan(const YAML::Mark& mark, const std::string& text) {
  if (mark.is_null() || mark.pos < 0) return Span::at(0);
  return Span::at(
      static_cast<uint32_t>(std::min<size_t>(static_cast<size_t>(mark.pos), text.size())));
}

/// Parses the file's one YAML document. A syntax error (after which yaml-cpp
/// cannot go on) or a second document is reported; null = nothing to read.
inline std::optional<YAML::Node> loadDocument(Reader& r, const char* what) {
  const std::string& text = r.file().text();
  if (text.size() > kMaxFileBytes) {
    r.diags().error(Span::at(0), std::string("the ") + what + " is too large (" +
                                     std::to_string(text.size()) + " bytes; at most " +
                                     std::to_string(kMaxFileBytes) + ")");
    return std::nullopt;
  }
  try {
    // First the documents alone, by events. YAML::LoadAll is not used: on a
    // stray ',' at the top level yaml-cpp 0.7 yields empty documents at the
    // same spot forever, so LoadAll never returns. Here a document that
    // starts where the one before it did is that stray character.
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts docs;
    for (int i = 0; i < 3 && parser.HandleNextDocument(docs); ++i) {
    }
    const std::vector<int>& starts = docs.starts;
    size_t stuck = 1;
    while (stuck < starts.size() && starts[stuck] > starts[stuck - 1]) ++stuck;
    if (stuck < starts.size()) {
      const size_t pos = std::min(static_cast<size_t>(std::max(starts[stuck], 0)), text.size());
      r.diags().error(
          Span::at(static_cast<uint32_t>(pos)),
          "invalid YAML: unexpected " + (pos < text.size() ? "'" + std::string(1, text[pos]) + "'"
                                                           : std::string("end of file")));
      return std::nullopt;
    }
    if (starts.size() >= 2) {
      r.diags().error(Span::at(static_cast<uint32_t>(std::max(starts[1], 0))),
                      std::string("a ") + what + " holds one YAML document; this is a second one");
      return std::nullopt;
    }
    // Then the one document as nodes (Load reads only the first).
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    r.diags().error(markSpan(e.mark, text), "invalid YAML: " + e.msg);
    return std::nullopt;
  }
}

}  // namespace sstar::mission::yaml_reader
