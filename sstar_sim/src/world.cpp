// The world file loader (docs/world.md), with yaml-cpp.
//
// yaml-cpp marks every node with its line and column, so each problem names
// the place it is at. The loader never throws and never stops at the first
// problem: a YAML syntax error is one error (yaml-cpp cannot go on after
// one), everything else is collected so that one run shows it all.
//
// Hostile input is bounded before it costs memory or time: the file's size,
// then the number of YAML nodes it holds (counted by events, before any node
// is built), then the nodes read once aliases are expanded, the length of
// every list, every number's range, and the number of errors reported.
#include "sstar_sim/world.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

namespace sstar::sim {

namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxFileBytes = 4u << 20;  // 4 MiB
constexpr size_t kMaxYamlNodes = 1u << 20;  // in the file, each alias counted once
constexpr size_t kMaxVisits = 1u << 21;     // read, aliases expanded
constexpr size_t kMaxErrors = 100;
constexpr size_t kMaxObjects = 20000;
constexpr size_t kMaxRobots = 1000;
constexpr size_t kMaxLights = 8;
constexpr size_t kMaxNameLength = 64;
constexpr size_t kMaxTextLength = 4096;
constexpr double kMinLength = 0.001;  // m: smaller shapes are degenerate for collision
constexpr double kMaxLength = 10000;  // m: sizes and coordinates
constexpr double kMaxAngle = 1000;    // rad, before normalising
constexpr double kCheckHeight = 0.5;  // m: objects whose bottom is higher clear the rover
constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------
// Small helpers.

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

/// "; did you mean 'x'?" for the closest candidate, or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 64) return "";
  std::string best;
  size_t best_distance = std::max<size_t>(1, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = editDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best.empty() ? "" : "; did you mean '" + best + "'?";
}

std::string joinQuoted(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "'" : ", '") + w + "'";
  return out;
}

/// "nothing", "a list", "a map" or the (shortened, printable) text.
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  std::string s = n.Scalar();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return (n.Tag() == "!" ? "the text '" : "'") + s + "'";
}

bool isIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

double normaliseAngle(double a) {
  if (a >= -kPi && a < kPi) return a;  // as written
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

const std::vector<std::pair<std::string, Colour>>& namedColours() {
  static const std::vector<std::pair<std::string, Colour>> colours = {
      {"red", {0.9, 0.1, 0.1}},      {"green", {0.1, 0.75, 0.1}},  {"blue", {0.1, 0.2, 0.9}},
      {"yellow", {0.95, 0.85, 0.1}}, {"cyan", {0.1, 0.8, 0.85}},   {"magenta", {0.85, 0.1, 0.8}},
      {"orange", {0.95, 0.5, 0.1}},  {"white", {1, 1, 1}},         {"black", {0.02, 0.02, 0.02}},
      {"grey", {0.5, 0.5, 0.5}},     {"gray", {0.5, 0.5, 0.5}},    {"brown", {0.45, 0.3, 0.18}},
      {"sand", {0.76, 0.65, 0.45}},  {"rock", {0.42, 0.38, 0.34}},
  };
  return colours;
}

const std::vector<std::pair<std::string, TextureKind>>& builtinTextures() {
  static const std::vector<std::pair<std::string, TextureKind>> textures = {
      {"none", TextureKind::kNone},
      {"checker", TextureKind::kChecker},
      {"stripes", TextureKind::kStripes},
      {"noise", TextureKind::kNoise},
  };
  return textures;
}

// ---------------------------------------------------------------------------
// The reader: where things are, errors, and the budget of nodes.

struct TooManyNodes {
  YAML::Mark mark;
};

/// Counts the file's nodes and documents by events, before any node is built.
class Census : public YAML::EventHandler {
 public:
  std::vector<int> starts;
  size_t nodes = 0;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark.pos); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    count(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnMapEnd() override {}

 private:
  void count(const YAML::Mark& m) {
    if (++nodes > kMaxYamlNodes) throw TooManyNodes{m};
  }
};

class Reader {
 public:
  Reader(std::string file, const std::string& text, std::vector<WorldError>& errors)
      : file_(std::move(file)), text_(text), errors_(errors), first_(errors.size()) {}

  const std::string& text() const { return text_; }

  /// Reports a problem; past kMaxErrors only those marked `always`.
  void error(const YAML::Mark& m, std::string message, bool always = false) {
    if (count_ >= kMaxErrors && !always) {
      capped_ = true;
      return;
    }
    ++count_;
    WorldError e;
    e.file = file_;
    if (!m.is_null() && m.line >= 0) {
      e.line = m.line + 1;
      e.column = m.column + 1;
    }
    e.message = std::move(message);
    errors_.push_back(std::move(e));
  }

  /// Sorts this run's errors by position and adds the cap notice if needed.
  void finish() {
    std::stable_sort(errors_.begin() + static_cast<std::ptrdiff_t>(first_), errors_.end(),
                     [](const WorldError& a, const WorldError& b) {
                       return std::make_pair(a.line, a.column) < std::make_pair(b.line, b.column);
                     });
    if (capped_) {
      errors_.push_back(WorldError{file_, 0, 0,
                                   "too many errors (more than " + std::to_string(kMaxErrors) +
                                       "); the rest are not shown"});
    }
  }

  bool failed() const { return count_ > 0 || capped_ || exhausted_; }

  /// Where `n` is; null nodes (whose mark is the next token's) get `fallback`.
  static YAML::Mark mark(const YAML::Node& n, const YAML::Mark& fallback) {
    if (!n.IsDefined() || n.IsNull()) return fallback;
    const YAML::Mark m = n.Mark();
    return m.is_null() ? fallback : m;
  }

  /// Counts a node read; false (after one error) once the budget is spent.
  bool visit(const YAML::Mark& where) {
    if (visits_ < kMaxVisits) {
      ++visits_;
      return true;
    }
    if (!exhausted_) {
      exhausted_ = true;
      error(where,
            "the world is too complex (more than " + std::to_string(kMaxVisits) +
                " nodes once its aliases are expanded); stopping here",
            /*always=*/true);
    }
    return false;
  }
  bool exhausted() const { return exhausted_; }
  /// Whether further errors would be dropped.
  bool quiet() const { return exhausted_ || capped_; }

 private:
  std::string file_;
  const std::string& text_;
  std::vector<WorldError>& errors_;
  size_t first_;
  size_t count_ = 0;
  size_t visits_ = 0;
  bool capped_ = false;
  bool exhausted_ = false;
};

// ---------------------------------------------------------------------------
// A YAML map read key by key, with typed accessors that report what is wrong.
// ok() is false once anything in it was wrong.

class MapView {
 public:
  MapView(Reader& r, const YAML::Node& node, const YAML::Mark& where, std::string what)
      : r_(r), where_(Reader::mark(node, where)), what_(std::move(what)) {
    if (!node.IsMap()) {
      is_map_ = false;
      fail(where_,
           what_ + " must be a map of keys (such as 'key: value'), found " + describe(node));
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      const YAML::Mark key_mark = Reader::mark(key, where_);
      if (!r_.visit(key_mark)) {
        ok_ = false;
        return;
      }
      if (!key.IsScalar()) {
        fail(key_mark, "a key in " + what_ + " must be a plain name, found " + describe(key));
        continue;
      }
      const std::string& k = key.Scalar();
      auto [pos, fresh] =
          entries_.emplace(k, Entry{it->second, key_mark, Reader::mark(it->second, key_mark)});
      if (!fresh) {
        fail(key_mark, "key '" + k + "' appears twice in " + what_ + " (first at line " +
                           std::to_string(pos->second.key_mark.line + 1) + ")");
        continue;
      }
      order_.push_back(k);
    }
  }

  /// Reports every key not in `keys`; `elsewhere` may explain a key that
  /// belongs to another kind of thing.
  void allowKeys(const std::vector<std::string>& keys,
                 const std::function<std::string(const std::string&)>& elsewhere = {}) {
    for (const auto& k : order_) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
      if (r_.quiet()) return;  // nothing more would be shown
      std::string hint = elsewhere ? elsewhere(k) : "";
      if (hint.empty()) hint = didYouMean(k, keys);
      if (hint.empty()) hint = " (its keys: " + joinQuoted(keys) + ")";
      std::string shown = k.size() > 40 ? k.substr(0, 37) + "..." : k;
      for (char& c : shown) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
      }
      fail(entries_.at(k).key_mark, "unknown key '" + shown + "' in " + what_ + hint);
    }
  }

  bool isMap() const { return is_map_; }
  bool ok() const { return ok_ && is_map_; }
  const YAML::Mark& where() const { return where_; }
  const std::string& what() const { return what_; }
  void setWhat(std::string what) { what_ = std::move(what); }
  void fail(const YAML::Mark& at, std::string message) {
    // Past the node budget the views are cut short; what they lack is not
    // the file's fault.
    if (!r_.exhausted()) r_.error(at, std::move(message));
    ok_ = false;
  }

  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  const YAML::Node* node(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second.value;
  }
  YAML::Mark keyMark(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? where_ : it->second.key_mark;
  }
  YAML::Mark valueMark(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? where_ : it->second.value_mark;
  }

  bool require(const std::string& key) {
    if (has(key) || !is_map_) return has(key);
    fail(where_, what_ + " needs a '" + key + "'");
    return false;
  }

  /// A number in [lo, hi] from a node; `label` names it in messages.
  std::optional<double> numberOf(const YAML::Node& v, const YAML::Mark& at,
                                 const std::string& label, double lo, double hi,
                                 const std::string& unit) {
    const std::string u = unit.empty() ? "" : " " + unit;
    if (v.IsScalar() && v.Tag() != "!") {
      std::string_view s = v.Scalar();
      if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == ".inf" || s == ".Inf" || s == ".INF" ||
          s == "-.inf" || s == "-.Inf" || s == "-.INF" || s == "+.inf") {
        fail(at, label + " must be a finite number, found " + describe(v));
        return std::nullopt;
      }
      if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);  // from_chars takes no '+'
      double d = 0;
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
      if (!s.empty() && end == s.data() + s.size()) {
        if (ec == std::errc::result_out_of_range || (ec == std::errc() && !std::isfinite(d))) {
          fail(at, label + " must be a finite number, found " + describe(v));
          return std::nullopt;
        }
        if (ec == std::errc()) {
          if (d < lo) {
            fail(at, label + " must be at least " + formatNumber(lo) + u + ", found " +
                         formatNumber(d));
            return std::nullopt;
          }
          if (d > hi) {
            fail(at,
                 label + " must be at most " + formatNumber(hi) + u + ", found " + formatNumber(d));
            return std::nullopt;
          }
          return d;
        }
      }
    }
    fail(at, label + " must be a number" + (unit.empty() ? "" : " (" + unit + ")") + ", found " +
                 describe(v));
    return std::nullopt;
  }

  std::optional<double> number(const std::string& key, double lo, double hi,
                               const std::string& unit) {
    const YAML::Node* v = node(key);
    if (!v) return std::nullopt;
    return numberOf(*v, valueMark(key), "'" + key + "'", lo, hi, unit);
  }

  std::optional<int64_t> integer(const std::string& key, int64_t lo, int64_t hi) {
    const YAML::Node* v = node(key);
    if (!v) return std::nullopt;
    const YAML::Mark at = valueMark(key);
    if (v->IsScalar() && v->Tag() != "!") {
      std::string_view s = v->Scalar();
      if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
      int64_t i = 0;
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
      if (!s.empty() && end == s.data() + s.size() &&
          (ec == std::errc() || ec == std::errc::result_out_of_range)) {
        if (ec == std::errc() && i >= lo && i <= hi) return i;
        fail(at, "'" + key + "' must be a whole number from " + std::to_string(lo) + " to " +
                     std::to_string(hi) + ", found " + describe(*v));
        return std::nullopt;
      }
    }
    fail(at, "'" + key + "' must be a whole number, found " + describe(*v));
    return std::nullopt;
  }

  std::optional<bool> boolean(const std::string& key) {
    const YAML::Node* v = node(key);
    if (!v) return std::nullopt;
    if (v->IsScalar() && v->Tag() != "!") {
      const std::string& s = v->Scalar();
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    fail(valueMark(key), "'" + key + "' must be true or false, found " + describe(*v));
    return std::nullopt;
  }

  std::optional<std::string> text(const std::string& key, size_t max_length) {
    const YAML::Node* v = node(key);
    if (!v) return std::nullopt;
    if (v->IsNull()) return std::string();
    if (!v->IsScalar()) {
      fail(valueMark(key), "'" + key + "' must be text, found " + describe(*v));
      return std::nullopt;
    }
    if (v->Scalar().size() > max_length) {
      fail(valueMark(key),
           "'" + key + "' is longer than " + std::to_string(max_length) + " characters");
      return std::nullopt;
    }
    return v->Scalar();
  }

  /// A name a mission or a ROS namespace can use.
  std::optional<std::string> name(const std::string& key) {
    std::optional<std::string> s = text(key, 1 << 20);
    if (!s) return std::nullopt;
    if (s->size() > kMaxNameLength) {
      fail(valueMark(key),
           "'" + key + "' is longer than " + std::to_string(kMaxNameLength) + " characters");
      return std::nullopt;
    }
    if (!isIdentifier(*s)) {
      fail(valueMark(key), "'" + key + "' must be a name (a letter or '_', then letters, digits " +
                               "and '_'), found " + describe(*node(key)));
      return std::nullopt;
    }
    return s;
  }

  /// Exactly `n` numbers in [lo, hi], as a list.
  std::optional<std::vector<double>> numbers(const std::string& key, size_t n, double lo, double hi,
                                             const std::string& unit, const std::string& form) {
    const YAML::Node* v = node(key);
    if (!v) return std::nullopt;
    const YAML::Mark at = valueMark(key);
    if (!v->IsSequence() || v->size() != n) {
      fail(at, "'" + key + "' must be " + form + ", found " +
                   (v->IsSequence() ? "a list of " + std::to_string(v->size()) : describe(*v)));
      return std::nullopt;
    }
    std::vector<double> out;
    bool good = true;
    for (size_t i = 0; i < n; ++i) {
      const YAML::Node item = (*v)[i];
      const YAML::Mark item_at = Reader::mark(item, at);
      if (!r_.visit(item_at)) return std::nullopt;
      auto d = numberOf(item, item_at, "each number of '" + key + "'", lo, hi, unit);
      if (!d) good = false;
      out.push_back(d.value_or(0));
    }
    if (!good) return std::nullopt;
    return out;
  }

  /// Either one number (the same on every axis) or a list of `n`.
  std::optional<std::vector<double>> extents(const std::string& key, size_t n,
                                             const std::string& form) {
    const YAML::Node* v = node(key);
    if (!v) return std::nullopt;
    if (v->IsScalar()) {
      auto d = number(key, kMinLength, kMaxLength, "m");
      if (!d) return std::nullopt;
      return std::vector<double>(n, *d);
    }
    return numbers(key, n, kMinLength, kMaxLength, "m", form);
  }

  std::optional<Colour> colour(const std::string& key) {
    const YAML::Node* v = node(key);
    if (!v) return std::nullopt;
    if (v->IsScalar()) {
      const std::string& s = v->Scalar();
      std::vector<std::string> names;
      for (const auto& [n, c] : namedColours()) {
        if (s == n) return c;
        names.push_back(n);
      }
      std::string hint = didYouMean(s, names);
      fail(valueMark(key), "unknown colour " + describe(*v) +
                               (hint.empty() ? " (write [r, g, b] with each in [0, 1], or one of " +
                                                   joinQuoted(names) + ")"
                                             : hint));
      return std::nullopt;
    }
    auto rgb = numbers(key, 3, 0, 1, "", "a colour name or [r, g, b] with each in [0, 1]");
    if (!rgb) return std::nullopt;
    return Colour{(*rgb)[0], (*rgb)[1], (*rgb)[2]};
  }

  /// The items of a list of at most `max`; absent or null = none.
  std::vector<std::pair<YAML::Node, YAML::Mark>> list(const std::string& key, size_t max) {
    std::vector<std::pair<YAML::Node, YAML::Mark>> items;
    const YAML::Node* v = node(key);
    if (!v || v->IsNull()) return items;
    const YAML::Mark at = valueMark(key);
    if (!v->IsSequence()) {
      fail(at, "'" + key + "' must be a list ('- ...' lines or [a, b]), found " + describe(*v));
      return items;
    }
    if (v->size() > max) {
      fail(at, "too many " + key + " (" + std::to_string(v->size()) + "; at most " +
                   std::to_string(max) + ")");
      return items;
    }
    for (const YAML::Node& item : *v) {
      const YAML::Mark item_at = Reader::mark(item, at);
      if (!r_.visit(item_at)) {
        ok_ = false;
        break;
      }
      items.emplace_back(item, item_at);
    }
    return items;
  }

 private:
  struct Entry {
    YAML::Node value;
    YAML::Mark key_mark;
    YAML::Mark value_mark;
  };
  Reader& r_;
  YAML::Mark where_;
  std::string what_;
  bool is_map_ = true;
  bool ok_ = true;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
};

// ---------------------------------------------------------------------------
// Paths and textures.

std::string resolve(const std::string& directory, const std::string& path) {
  if (directory.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(directory) / path).lexically_normal().string();
}

bool endsWithPng(const std::string& s) {
  if (s.size() < 4) return false;
  std::string tail = s.substr(s.size() - 4);
  std::transform(tail.begin(), tail.end(), tail.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return tail == ".png";
}

/// Reads `prefix`texture, `prefix`texture_colour, `prefix`texture_scale.
void readTexture(MapView& m, const World& w, Texture& t) {
  if (auto s = m.text("texture", 4096)) {
    if (endsWithPng(*s)) {
      const std::string path = resolve(w.directory, *s);
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        m.fail(m.valueMark("texture"),
               "texture file '" + *s + "' not found (looked for '" + path + "')");
      } else {
        std::ifstream in(path, std::ios::binary);
        char magic[8] = {};
        in.read(magic, 8);
        if (!in || std::string_view(magic, 8) != std::string_view("\x89PNG\r\n\x1a\n", 8)) {
          m.fail(m.valueMark("texture"), "texture file '" + *s + "' is not a PNG image");
        } else {
          t.kind = TextureKind::kImage;
          t.image = path;
        }
      }
    } else {
      std::vector<std::string> names;
      bool found = false;
      for (const auto& [n, k] : builtinTextures()) {
        names.push_back(n);
        if (*s == n) {
          t.kind = k;
          found = true;
        }
      }
      if (!found) {
        std::string hint = didYouMean(*s, names);
        m.fail(m.valueMark("texture"),
               "unknown texture " + describe(*m.node("texture")) +
                   (hint.empty() ? " (built-in textures: " + joinQuoted(names) +
                                       ", or a .png file relative to the world file)"
                                 : hint));
      }
    }
  }
  if (auto c = m.colour("texture_colour")) t.colour2 = *c;
  if (auto d = m.number("texture_scale", kMinLength, kMaxLength, "m")) t.scale = *d;
}

// ---------------------------------------------------------------------------
// The parts of a world.

void readGround(Reader& r, const YAML::Node& node, const YAML::Mark& at, World& w) {
  MapView m(r, node, at, "the ground");
  if (!m.isMap()) return;
  m.allowKeys({"size", "colour", "texture", "texture_colour", "texture_scale", "friction"});
  if (m.require("size")) {
    if (auto s = m.extents("size", 2, "a length or [x, y] (m)")) {
      w.ground.size_x = (*s)[0];
      w.ground.size_y = (*s)[1];
    }
  }
  if (auto c = m.colour("colour")) w.ground.colour = *c;
  readTexture(m, w, w.ground.texture);
  if (auto f = m.number("friction", 0, 10, "")) w.ground.friction = *f;
}

void readSky(Reader& r, const YAML::Node& node, const YAML::Mark& at, World& w) {
  MapView m(r, node, at, "the sky");
  if (!m.isMap()) return;
  m.allowKeys({"colour", "horizon_colour"});
  if (auto c = m.colour("colour")) w.sky.colour = *c;
  w.sky.horizon_colour = w.sky.colour;
  if (auto c = m.colour("horizon_colour")) {
    w.sky.horizon_colour = *c;
    w.sky.gradient = true;
  }
}

void readLight(Reader& r, const YAML::Node& node, const YAML::Mark& at, World& w) {
  MapView m(r, node, at, "a light");
  if (!m.isMap()) return;
  m.allowKeys({"direction", "intensity", "colour"});
  Light l;
  if (m.require("direction")) {
    if (auto d = m.numbers("direction", 3, -1000, 1000, "", "[x, y, z]")) {
      const double n = std::sqrt((*d)[0] * (*d)[0] + (*d)[1] * (*d)[1] + (*d)[2] * (*d)[2]);
      if (n < 1e-9) {
        m.fail(m.valueMark("direction"), "a light's direction must not be [0, 0, 0]");
      } else {
        l.direction = Vec3{(*d)[0] / n, (*d)[1] / n, (*d)[2] / n};
      }
    }
  }
  if (auto i = m.number("intensity", 0, 10, "")) l.intensity = *i;
  if (auto c = m.colour("colour")) l.colour = *c;
  w.lights.push_back(l);
}

void readRobot(Reader& r, const YAML::Node& node, const YAML::Mark& at, World& w) {
  MapView m(r, node, at, "a robot");
  if (!m.isMap()) return;
  m.allowKeys({"name", "x", "y", "yaw", "urdf", "radius"});
  RobotStart s;
  s.line = m.where().line + 1;
  s.column = m.where().column + 1;
  if (m.require("name")) {
    if (auto n = m.name("name")) s.name = *n;
  }
  for (const char* k : {"x", "y"}) {
    if (!m.require(k)) continue;
    if (auto d = m.number(k, -kMaxLength, kMaxLength, "m")) (k[0] == 'x' ? s.x : s.y) = *d;
  }
  if (auto d = m.number("yaw", -kMaxAngle, kMaxAngle, "rad")) s.yaw = normaliseAngle(*d);
  if (auto u = m.text("urdf", 4096)) {
    if (u->rfind("package://", 0) == 0) {
      const std::string rest = u->substr(10);
      const size_t slash = rest.find('/');
      if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
        m.fail(m.valueMark("urdf"),
               "'urdf' must be package://<package>/<path>, found " + describe(*m.node("urdf")));
      } else {
        s.urdf = *u;
      }
    } else {
      const std::string path = resolve(w.directory, *u);
      std::error_code ec;
      if (u->empty() || !fs::is_regular_file(path, ec)) {
        m.fail(m.valueMark("urdf"), "URDF file '" + *u + "' not found (looked for '" + path +
                                        "'; write package://<package>/<path> for a package's)");
      } else {
        s.urdf = path;
      }
    }
  }
  if (auto d = m.number("radius", kMinLength, 100, "m")) s.radius = *d;
  if (m.ok()) w.robots.push_back(s);
}

const std::vector<std::string>& commonObjectKeys() {
  static const std::vector<std::string> keys = {"type",
                                                "name",
                                                "x",
                                                "y",
                                                "z",
                                                "yaw",
                                                "colour",
                                                "texture",
                                                "texture_colour",
                                                "texture_scale",
                                                "collides",
                                                "sonar",
                                                "camera",
                                                "traversable"};
  return keys;
}

const std::vector<std::pair<ObjectKind, std::vector<std::string>>>& kindKeys() {
  static const std::vector<std::pair<ObjectKind, std::vector<std::string>>> keys = {
      {ObjectKind::kRock, {"size", "seed", "vertices", "irregularity"}},
      {ObjectKind::kCube, {"size"}},
      {ObjectKind::kSphere, {"radius"}},
      {ObjectKind::kCylinder, {"radius", "height"}},
      {ObjectKind::kWall, {"from", "to", "height", "thickness"}},
  };
  return keys;
}

void readObject(Reader& r, const YAML::Node& node, const YAML::Mark& at, World& w) {
  MapView m(r, node, at, "an object");
  if (!m.isMap()) return;
  Object o;
  o.line = m.where().line + 1;
  o.column = m.where().column + 1;
  // The type decides which keys the object has.
  std::vector<std::string> kinds;
  for (const auto& [kind, keys] : kindKeys()) kinds.push_back(kindName(kind));
  if (!m.require("type")) return;
  auto type = m.text("type", 4096);
  if (!type) return;
  const std::vector<std::string>* own = nullptr;
  for (const auto& [kind, keys] : kindKeys()) {
    if (*type == kindName(kind)) {
      o.kind = kind;
      own = &keys;
    }
  }
  if (!own) {
    std::string hint = didYouMean(*type, kinds);
    m.fail(m.valueMark("type"), "unknown object type " + describe(*m.node("type")) +
                                    (hint.empty() ? " (one of " + joinQuoted(kinds) + ")" : hint));
    return;
  }
  std::vector<std::string> keys = commonObjectKeys();
  if (o.kind == ObjectKind::kWall) {  // placed by its ends
    keys.erase(
        std::remove_if(keys.begin(), keys.end(),
                       [](const std::string& k) { return k == "x" || k == "y" || k == "yaw"; }),
        keys.end());
  }
  keys.insert(keys.end(), own->begin(), own->end());
  const std::string what = std::string("a ") + kindName(o.kind);
  m.setWhat(what);
  m.allowKeys(keys, [&](const std::string& k) -> std::string {
    if (o.kind == ObjectKind::kWall && (k == "x" || k == "y" || k == "yaw"))
      return " (a wall is placed by 'from' and 'to')";
    std::string owners;
    for (const auto& [kind, ks] : kindKeys()) {
      if (std::find(ks.begin(), ks.end(), k) != ks.end())
        owners += (owners.empty() ? "" : ", ") + std::string(kindName(kind));
    }
    return owners.empty() ? "" : " (only for " + owners + ")";
  });

  if (auto n = m.name("name")) o.name = *n;
  if (o.kind != ObjectKind::kWall) {
    for (const char* k : {"x", "y"}) {
      if (!m.require(k)) continue;
      if (auto d = m.number(k, -kMaxLength, kMaxLength, "m")) (k[0] == 'x' ? o.x : o.y) = *d;
    }
    if (auto d = m.number("yaw", -kMaxAngle, kMaxAngle, "rad")) o.yaw = normaliseAngle(*d);
  }
  if (auto d = m.number("z", -kMaxLength, kMaxLength, "m")) o.z = *d;

  switch (o.kind) {
    case ObjectKind::kSphere:
      if (m.require("radius")) {
        if (auto d = m.number("radius", kMinLength, kMaxLength, "m")) o.radius = *d;
      }
      o.size = Vec3{2 * o.radius, 2 * o.radius, 2 * o.radius};
      o.colour = Colour{0.9, 0.1, 0.1};
      break;
    case ObjectKind::kCylinder:
      if (m.require("radius")) {
        if (auto d = m.number("radius", kMinLength, kMaxLength, "m")) o.radius = *d;
      }
      if (m.require("height")) {
        if (auto d = m.number("height", kMinLength, kMaxLength, "m")) o.size.z = *d;
      }
      o.size.x = o.size.y = 2 * o.radius;
      break;
    case ObjectKind::kCube:
    case ObjectKind::kRock:
      if (m.require("size")) {
        if (auto s = m.extents("size", 3, "a length or [x, y, z] (m)"))
          o.size = Vec3{(*s)[0], (*s)[1], (*s)[2]};
      }
      if (o.kind == ObjectKind::kRock) {
        o.colour = Colour{0.42, 0.38, 0.34};
        o.irregularity = 0.3;
        if (auto i = m.integer("seed", 0, 4294967295LL)) o.seed = static_cast<uint32_t>(*i);
        if (auto i = m.integer("vertices", 4, 256)) o.vertices = static_cast<int>(*i);
        if (auto d = m.number("irregularity", 0, 0.9, "")) o.irregularity = *d;
      }
      break;
    case ObjectKind::kWall: {
      o.colour = Colour{0.7, 0.7, 0.7};
      std::optional<std::vector<double>> from, to;
      if (m.require("from"))
        from = m.numbers("from", 2, -kMaxLength, kMaxLength, "m", "[x, y] (m)");
      if (m.require("to")) to = m.numbers("to", 2, -kMaxLength, kMaxLength, "m", "[x, y] (m)");
      double height = 1.0, thickness = 0.1;
      if (auto d = m.number("height", kMinLength, kMaxLength, "m")) height = *d;
      if (auto d = m.number("thickness", kMinLength, kMaxLength, "m")) thickness = *d;
      if (from && to) {
        o.x1 = (*from)[0];
        o.y1 = (*from)[1];
        o.x2 = (*to)[0];
        o.y2 = (*to)[1];
        const double length = std::hypot(o.x2 - o.x1, o.y2 - o.y1);
        if (length < kMinLength) {
          m.fail(m.valueMark("to"), "a wall's 'from' and 'to' must be at least " +
                                        formatNumber(kMinLength) + " m apart");
        }
        o.x = (o.x1 + o.x2) / 2;
        o.y = (o.y1 + o.y2) / 2;
        o.yaw = std::atan2(o.y2 - o.y1, o.x2 - o.x1);
        o.size = Vec3{length, thickness, height};
      }
      break;
    }
  }

  if (auto c = m.colour("colour")) o.colour = *c;
  readTexture(m, w, o.texture);
  auto traversable = m.boolean("traversable");
  auto collides = m.boolean("collides");
  o.interaction.traversable = traversable.value_or(false);
  o.interaction.collides = collides.value_or(!o.interaction.traversable);
  if (o.interaction.traversable && o.interaction.collides) {
    m.fail(m.keyMark("collides"),
           what +
               " cannot both collide and be traversable (the rover drives over a "
               "traversable object; leave 'collides' out or set it to false)");
  }
  if (auto b = m.boolean("sonar")) o.interaction.sonar = *b;
  if (auto b = m.boolean("camera")) o.interaction.camera = *b;
  if (m.ok()) w.objects.push_back(std::move(o));
}

// ---------------------------------------------------------------------------
// Checks across the world.

std::string objectLabel(const Object& o) {
  std::string s = std::string(kindName(o.kind));
  if (!o.name.empty()) s += " '" + o.name + "'";
  return s + " (line " + std::to_string(o.line) + ")";
}

YAML::Mark markOf(int line, int column) {
  YAML::Mark m;
  m.line = line - 1;
  m.column = column - 1;
  return m;
}

/// The distance from (px, py) to the object's footprint (0 inside it).
double footprintDistance(const Object& o, double px, double py) {
  const double dx = px - o.x, dy = py - o.y;
  if (o.kind == ObjectKind::kSphere || o.kind == ObjectKind::kCylinder) {
    return std::max(0.0, std::hypot(dx, dy) - o.radius);
  }
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double ex = std::max(0.0, std::abs(lx) - o.size.x / 2);
  const double ey = std::max(0.0, std::abs(ly) - o.size.y / 2);
  return std::hypot(ex, ey);
}

void checkWorld(Reader& r, const World& w) {
  const double hx = w.ground.size_x / 2 + 1e-9, hy = w.ground.size_y / 2 + 1e-9;
  auto onGround = [&](double x, double y) { return std::abs(x) <= hx && std::abs(y) <= hy; };
  const std::string ground = formatNumber(w.ground.size_x) + " x " + formatNumber(w.ground.size_y) +
                             " m, centred on the origin";
  std::map<std::string, int> names;  // name -> line
  auto claim = [&](const std::string& name, int line, int column) {
    if (name.empty()) return;
    auto [pos, fresh] = names.emplace(name, line);
    if (!fresh) {
      r.error(markOf(line, column), "the name '" + name + "' is used twice (first at line " +
                                        std::to_string(pos->second) + "); names must be unique");
    }
  };
  for (const Object& o : w.objects) {
    claim(o.name, o.line, o.column);
    const bool inside = o.kind == ObjectKind::kWall ? onGround(o.x1, o.y1) && onGround(o.x2, o.y2)
                                                    : onGround(o.x, o.y);
    if (w.ground.size_x > 0 && !inside) {
      r.error(markOf(o.line, o.column), objectLabel(o) + " is not on the ground (" + ground + ")");
    }
  }
  for (size_t i = 0; i < w.robots.size(); ++i) {
    const RobotStart& s = w.robots[i];
    claim(s.name, s.line, s.column);
    if (w.ground.size_x > 0 && !onGround(s.x, s.y)) {
      r.error(markOf(s.line, s.column),
              "robot '" + s.name + "' starts off the ground (" + ground + ")");
    }
    for (const Object& o : w.objects) {
      if (!o.interaction.collides || o.z >= kCheckHeight) continue;
      if (footprintDistance(o, s.x, s.y) < s.radius) {
        r.error(markOf(s.line, s.column), "robot '" + s.name + "' starts inside or against " +
                                              objectLabel(o) + ": its clearance radius of " +
                                              formatNumber(s.radius) + " m overlaps it");
      }
    }
    for (size_t j = 0; j < i; ++j) {
      const RobotStart& t = w.robots[j];
      if (std::hypot(s.x - t.x, s.y - t.y) < s.radius + t.radius) {
        r.error(markOf(s.line, s.column), "robots '" + t.name + "' (line " +
                                              std::to_string(t.line) + ") and '" + s.name +
                                              "' start too close together (" +
                                              formatNumber(std::hypot(s.x - t.x, s.y - t.y)) +
                                              " m apart; their clearance radii add up to " +
                                              formatNumber(s.radius + t.radius) + " m)");
      }
    }
  }
}

// ---------------------------------------------------------------------------
// The document.

std::optional<YAML::Node> loadDocument(Reader& r) {
  const std::string& text = r.text();
  if (text.size() > kMaxFileBytes) {
    r.error(YAML::Mark::null_mark(), "the world file is too large (" + std::to_string(text.size()) +
                                         " bytes; at most " + std::to_string(kMaxFileBytes) + ")");
    return std::nullopt;
  }
  auto markAt = [&](int pos) {
    // A Mark from a byte offset, for the document starts.
    YAML::Mark m;
    const size_t p = std::min(static_cast<size_t>(std::max(pos, 0)), text.size());
    m.pos = static_cast<int>(p);
    m.line = static_cast<int>(std::count(text.begin(), text.begin() + p, '\n'));
    const size_t nl = text.rfind('\n', p == 0 ? 0 : p - 1);
    m.column = static_cast<int>(nl == std::string::npos || p == 0 ? p : p - nl - 1);
    return m;
  };
  try {
    // First the documents by events: counts nodes without building them, and
    // does not use LoadAll, which on a stray ',' at the top level yields
    // empty documents at the same spot forever in yaml-cpp 0.7.
    std::istringstream in(text);
    YAML::Parser parser(in);
    Census census;
    for (int i = 0; i < 3 && parser.HandleNextDocument(census); ++i) {
    }
    const std::vector<int>& starts = census.starts;
    size_t stuck = 1;
    while (stuck < starts.size() && starts[stuck] > starts[stuck - 1]) ++stuck;
    if (stuck < starts.size()) {
      const YAML::Mark m = markAt(starts[stuck]);
      const size_t p = static_cast<size_t>(m.pos);
      r.error(m,
              "invalid YAML: unexpected " + (p < text.size() ? "'" + std::string(1, text[p]) + "'"
                                                             : std::string("end of file")));
      return std::nullopt;
    }
    if (starts.size() >= 2) {
      r.error(markAt(starts[1]), "a world file holds one YAML document; this is a second one");
      return std::nullopt;
    }
    return YAML::Load(text);
  } catch (const TooManyNodes& e) {
    r.error(e.mark, "the world file is too complex (more than " + std::to_string(kMaxYamlNodes) +
                        " YAML nodes)");
  } catch (const YAML::DeepRecursion& e) {
    r.error(e.mark, "invalid YAML: nested too deeply (more than " + std::to_string(e.depth()) +
                        " levels of lists and maps)");
  } catch (const YAML::Exception& e) {
    r.error(e.mark, "invalid YAML: " + e.msg);
  } catch (const std::exception& e) {
    r.error(YAML::Mark::null_mark(), std::string("cannot read the world: ") + e.what());
  } catch (...) {
    r.error(YAML::Mark::null_mark(), "cannot read the world");
  }
  return std::nullopt;
}

void readWorld(Reader& r, const YAML::Node& root, World& w) {
  YAML::Mark start;  // line 1, column 1
  if (!root.IsDefined() || root.IsNull()) {
    r.error(start, "the world file is empty (it needs at least 'version: 1' and a 'ground')");
    return;
  }
  MapView m(r, root, start, "the world");
  if (!m.isMap()) return;
  m.allowKeys({"version", "name", "description", "ground", "sky", "ambient", "lights", "robots",
               "objects"});
  if (m.require("version")) {
    auto v = m.integer("version", 0, 1000000);
    if (!v) return;
    if (*v != 1) {
      m.fail(m.valueMark("version"), "unsupported world format version " + std::to_string(*v) +
                                         " (this simulator reads version 1)");
      return;
    }
    w.version = 1;
  }
  if (auto s = m.text("name", 256)) w.name = *s;
  if (auto s = m.text("description", kMaxTextLength)) w.description = *s;
  if (m.require("ground")) readGround(r, *m.node("ground"), m.valueMark("ground"), w);
  if (m.has("sky")) readSky(r, *m.node("sky"), m.valueMark("sky"), w);
  if (auto a = m.number("ambient", 0, 1, "")) w.ambient = *a;
  if (m.has("lights")) {
    for (const auto& [item, at] : m.list("lights", kMaxLights)) readLight(r, item, at, w);
  } else {
    Light sun;
    const double n = std::sqrt(0.4 * 0.4 + 0.3 * 0.3 + 1.0);
    sun.direction = Vec3{-0.4 / n, -0.3 / n, -1.0 / n};
    sun.intensity = 0.8;
    w.lights.push_back(sun);
  }
  for (const auto& [item, at] : m.list("robots", kMaxRobots)) readRobot(r, item, at, w);
  for (const auto& [item, at] : m.list("objects", kMaxObjects)) readObject(r, item, at, w);
  if (!r.exhausted()) checkWorld(r, w);
}

}  // namespace

std::string WorldError::str() const {
  if (line <= 0) return file + ": error: " + message;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + message;
}

const char* kindName(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kRock:
      return "rock";
    case ObjectKind::kCube:
      return "cube";
    case ObjectKind::kSphere:
      return "sphere";
    case ObjectKind::kCylinder:
      return "cylinder";
    case ObjectKind::kWall:
      return "wall";
  }
  return "object";
}

const Object* World::find(const std::string& object_name) const {
  for (const Object& o : objects) {
    if (!o.name.empty() && o.name == object_name) return &o;
  }
  return nullptr;
}

const RobotStart* World::findRobot(const std::string& robot_name) const {
  for (const RobotStart& r : robots) {
    if (r.name == robot_name) return &r;
  }
  return nullptr;
}

bool loadWorldFromString(const std::string& text, const std::string& name, World& out,
                         std::vector<WorldError>& errors) {
  try {
    Reader r(name, text, errors);
    World w;
    w.file = name;
    w.directory = fs::path(name).parent_path().string();
    if (std::optional<YAML::Node> root = loadDocument(r)) readWorld(r, *root, w);
    r.finish();
    if (r.failed()) return false;
    out = std::move(w);
    return true;
  } catch (...) {
    // Not expected (every reader step checks before it reads); an allocation
    // failure is the one thing left.
    errors.push_back(WorldError{name, 0, 0, "cannot read the world (out of memory?)"});
    return false;
  }
}

bool loadWorld(const std::string& path, World& out, std::vector<WorldError>& errors) {
  try {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      errors.push_back(WorldError{
          path, 0, 0, fs::exists(path, ec) ? "not a regular file" : "no such world file"});
      return false;
    }
    const auto size = fs::file_size(path, ec);
    if (ec) {
      errors.push_back(WorldError{path, 0, 0, "cannot read the world file: " + ec.message()});
      return false;
    }
    if (size > kMaxFileBytes) {
      errors.push_back(WorldError{path, 0, 0,
                                  "the world file is too large (" + std::to_string(size) +
                                      " bytes; at most " + std::to_string(kMaxFileBytes) + ")"});
      return false;
    }
    std::ifstream in(path, std::ios::binary);
    std::ostringstream buffer;
    if (in) buffer << in.rdbuf();
    const std::string text = buffer.str();
    if (!in || text.size() != size) {
      errors.push_back(WorldError{path, 0, 0, "cannot read the world file"});
      return false;
    }
    World w;
    if (!loadWorldFromString(text, path, w, errors)) return false;
    w.directory = fs::absolute(path, ec).parent_path().string();
    out = std::move(w);
    return true;
  } catch (...) {
    errors.push_back(WorldError{path, 0, 0, "cannot read the world file"});
    return false;
  }
}

std::vector<Vec3> rockVertices(const Object& rock) {
  // std::mt19937's sequence is fixed by the standard; the mapping to [0, 1)
  // is done here (the standard distributions differ between libraries).
  std::mt19937 gen(rock.seed);
  auto uniform = [&gen] { return static_cast<double>(gen() >> 8) / 16777216.0; };
  const int n = std::clamp(rock.vertices, 4, 256);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> points;
  points.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    // Evenly spread directions (a Fibonacci sphere), jittered, then pulled
    // in by up to `irregularity` of the way.
    const double zc = 1.0 - 2.0 * (i + 0.5) / n;
    const double ring = std::sqrt(std::max(0.0, 1.0 - zc * zc));
    const double phi = golden * i + (uniform() - 0.5) * golden * 0.5;
    const double k = 1.0 - rock.irregularity * uniform();
    points.push_back(Vec3{k * ring * std::cos(phi) * rock.size.x / 2,
                          k * ring * std::sin(phi) * rock.size.y / 2, k * zc * rock.size.z / 2});
  }
  return points;
}

}  // namespace sstar::sim
