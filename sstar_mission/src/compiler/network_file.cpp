// Network files (network_file.h, docs/network_file.md), read with the
// catalog files' YAML reader (yaml_reader.h).
#include "sstar_mission/network_file.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>

#include "sstar_mission/units.h"
#include "yaml_reader.h"

namespace sstar::mission {

namespace {

using namespace yaml_reader;

constexpr size_t kMaxIdLength = 256;
constexpr size_t kMaxUntilDepth = 100;

std::optional<double> parseNumber(std::string_view s) {
  if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
  double d = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(d))
    return std::nullopt;
  return d;
}

bool idChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '#' || c == '.' ||
         c == '/' || c == '-';
}

/// Where the characters of a scalar's value are in the file: exact for a
/// plain or simply quoted scalar, else every position maps to its start.
class ScalarText {
 public:
  ScalarText(const SourceFile& file, const YAML::Node& node, Span span)
      : text_(node.Scalar()), span_(span) {
    const std::string& src = file.text();
    const size_t quote = (span.begin < src.size() && (src[span.begin] == '"' || src[span.begin] == '\''))
                             ? 1 : 0;
    exact_ = span.begin + quote + text_.size() <= src.size() &&
             src.compare(span.begin + quote, text_.size(), text_) == 0;
    base_ = span.begin + static_cast<uint32_t>(quote);
  }
  const std::string& text() const { return text_; }
  Span at(size_t from, size_t to) const {
    if (!exact_) return span_;
    return Span{base_ + static_cast<uint32_t>(from),
                base_ + static_cast<uint32_t>(std::max(to, from + 1))};
  }

 private:
  std::string text_;
  Span span_;
  uint32_t base_ = 0;
  bool exact_ = false;
};

/// The `until` condition: comparisons of representation fields, symbols and
/// numbers, joined by &&, || and !, with parentheses.
class UntilParser {
 public:
  UntilParser(const ScalarText& text, const Catalog& catalog, Diagnostics& diags,
              std::set<std::string>& reps)
      : t_(text), s_(text.text()), catalog_(catalog), diags_(diags), reps_(reps) {}

  std::optional<ir::Expr> parse() {
    skip();
    if (pos_ >= s_.size()) return fail(0, 1, "'until' is empty: write a condition such as "
                                             "'TargetList.analysed == TargetList.count'");
    std::optional<ir::Expr> e = orExpr(0);
    if (!e) return std::nullopt;
    skip();
    if (pos_ < s_.size())
      return fail(pos_, pos_ + 1, "unexpected '" + std::string(1, s_[pos_]) + "' in 'until'");
    return e;
  }

 private:
  std::nullopt_t fail(size_t from, size_t to, std::string message) {
    if (!failed_) diags_.error(t_.at(from, to), std::move(message));
    failed_ = true;
    return std::nullopt;
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool take(std::string_view op) {
    skip();
    if (s_.compare(pos_, op.size(), op) != 0) return false;
    pos_ += op.size();
    return true;
  }
  static ir::Expr join(ir::Expr::Op op, ir::Expr a, ir::Expr b) {
    ir::Expr e;
    e.op = op;
    e.span = a.span.to(b.span);
    e.children.push_back(std::move(a));
    e.children.push_back(std::move(b));
    return e;
  }

  std::optional<ir::Expr> orExpr(size_t depth) {
    std::optional<ir::Expr> lhs = andExpr(depth);
    while (lhs && take("||")) {
      std::optional<ir::Expr> rhs = andExpr(depth);
      if (!rhs) return std::nullopt;
      lhs = join(ir::Expr::Op::Or, std::move(*lhs), std::move(*rhs));
    }
    return lhs;
  }
  std::optional<ir::Expr> andExpr(size_t depth) {
    std::optional<ir::Expr> lhs = unary(depth);
    while (lhs && take("&&")) {
      std::optional<ir::Expr> rhs = unary(depth);
      if (!rhs) return std::nullopt;
      lhs = join(ir::Expr::Op::And, std::move(*lhs), std::move(*rhs));
    }
    return lhs;
  }
  std::optional<ir::Expr> unary(size_t depth) {
    skip();
    const size_t at = pos_;
    if (depth >= kMaxUntilDepth)
      return fail(at, at + 1, "'until' is nested too deeply (more than " +
                                  std::to_string(kMaxUntilDepth) + " levels)");
    if (take("!") && !(pos_ < s_.size() && s_[pos_] == '=')) {
      std::optional<ir::Expr> operand = unary(depth + 1);
      if (!operand) return std::nullopt;
      ir::Expr e;
      e.op = ir::Expr::Op::Not;
      e.span = t_.at(at, pos_);
      e.children.push_back(std::move(*operand));
      return e;
    }
    pos_ = at;
    if (take("(")) {
      std::optional<ir::Expr> inner = orExpr(depth + 1);
      if (!inner) return std::nullopt;
      if (!take(")")) return fail(at, at + 1, "this '(' in 'until' is not closed");
      return inner;
    }
    std::optional<ir::Expr> lhs = operand();
    if (!lhs) return std::nullopt;
    static const std::pair<const char*, ir::Expr::Op> kOps[] = {
        {"==", ir::Expr::Op::Eq}, {"!=", ir::Expr::Op::Ne}, {"<=", ir::Expr::Op::Le},
        {">=", ir::Expr::Op::Ge}, {"<", ir::Expr::Op::Lt},  {">", ir::Expr::Op::Gt}};
    for (const auto& [text, op] : kOps) {
      if (!take(text)) continue;
      std::optional<ir::Expr> rhs = operand();
      if (!rhs) return std::nullopt;
      return join(op, std::move(*lhs), std::move(*rhs));
    }
    skip();
    return fail(pos_, pos_ + 1,
                "expected a comparison (==, !=, <, <=, >, >=) after '" + lhs->text + "' in 'until'");
  }

  std::optional<ir::Expr> operand() {
    skip();
    const size_t at = pos_;
    if (pos_ >= s_.size()) return fail(at, at + 1, "'until' ends where a value should be");
    const char c = s_[pos_];
    ir::Expr e;
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
      size_t end = pos_ + 1;
      while (end < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[end])) ||
                                 s_[end] == '.' ||
                                 ((s_[end] == '-' || s_[end] == '+') &&
                                  (s_[end - 1] == 'e' || s_[end - 1] == 'E'))))
        ++end;
      const std::string word = s_.substr(pos_, end - pos_);
      std::optional<double> d = parseNumber(word);
      if (!d) return fail(at, end, "'" + word + "' is not a number");
      pos_ = end;
      e.op = ir::Expr::Op::Number;
      e.number = *d;
      e.text = word;
      e.span = t_.at(at, end);
      return e;
    }
    if (!(std::isalpha(static_cast<unsigned char>(c)) || c == '_'))
      return fail(at, at + 1, "expected a representation field, a symbol or a number in 'until', "
                              "found '" + std::string(1, c) + "'");
    auto word = [&] {
      const size_t b = pos_;
      while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
        ++pos_;
      return s_.substr(b, pos_ - b);
    };
    const std::string name = word();
    std::string field;
    size_t field_at = pos_;
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      field_at = pos_;
      field = word();
      if (field.empty()) return fail(field_at, field_at + 1, "a field name must follow '" + name + ".'");
    }
    e.text = s_.substr(at, pos_ - at);
    e.span = t_.at(at, pos_);
    if (field.empty()) {
      if (const SymbolInfo* sym = catalog_.findSymbol(name)) {
        if (sym->kind == SymbolInfo::Kind::Number) {
          e.op = ir::Expr::Op::Number;
          e.number = toSI(sym->number, sym->unit);
          return e;
        }
        e.op = ir::Expr::Op::Field;
        e.representation = sym->representation;
        e.field = sym->field;
        reps_.insert(sym->representation);
        return e;
      }
    }
    const RepresentationInfo* rep = catalog_.findRepresentation(name);
    if (rep == nullptr) {
      std::vector<std::string> names = catalog_.representationNames();
      if (field.empty()) {
        for (const auto& n : catalog_.symbolNames()) names.push_back(n);
      }
      std::string best = didYouMean(name, names);
      return fail(at, at + name.size(),
                  "'" + name + "' is no representation" + (field.empty() ? " or symbol" : "") +
                      " of this robot" + (best.empty() ? "" : "; did you mean '" + best + "'?"));
    }
    if (!field.empty() && !rep->fields.empty()) {
      const bool known = std::any_of(rep->fields.begin(), rep->fields.end(),
                                     [&](const FieldInfo& f) { return f.name == field; });
      if (!known) {
        std::vector<std::string> names;
        for (const auto& f : rep->fields) names.push_back(f.name);
        std::string best = didYouMean(field, names);
        return fail(field_at, field_at + field.size(),
                    "'" + rep->name + "' has no field '" + field + "'" +
                        (best.empty() ? " (its fields: " + joinQuoted(names) + ")"
                                      : "; did you mean '" + best + "'?"));
      }
    }
    e.op = ir::Expr::Op::Field;
    e.representation = rep->name;
    e.field = field;
    reps_.insert(rep->name);
    return e;
  }

  const ScalarText& t_;
  const std::string& s_;
  const Catalog& catalog_;
  Diagnostics& diags_;
  std::set<std::string>& reps_;
  size_t pos_ = 0;
  bool failed_ = false;
};

/// The slot a parameter binds, among the manifest's inputs and outputs.
const SlotSpec* slotOf(const BehaviourManifest& m, const ParamSpec& p) {
  for (const auto* list : {&m.inputs, &m.outputs}) {
    for (const SlotSpec& s : *list) {
      if (s.name == p.slot) return &s;
    }
  }
  return nullptr;
}

/// One argument: a number (in the parameter's unit, or "<number> <unit>"),
/// a symbol or a representation, as the parameter's kinds allow.
std::optional<PlanBinding> readArgument(Reader& r, const Catalog& catalog,
                                        const BehaviourManifest& m, const ParamSpec& p,
                                        const YAML::Node& v, Span at, std::set<std::string>& reps) {
  Diagnostics& diags = r.diags();
  const std::string what = "parameter '" + p.name + "' of '" + m.name + "'";
  if (!v.IsScalar()) {
    diags.error(at, what + " takes one value, found " + Reader::describe(v));
    return std::nullopt;
  }
  const std::string& s = v.Scalar();
  const bool plain = v.Tag() != "!";
  auto number = [&](double value, const std::string& unit) -> std::optional<PlanBinding> {
    if ((p.kinds & kNumberArg) == 0) {
      diags.error(at, what + " takes a representation or a symbol, not a number");
      return std::nullopt;
    }
    std::string error;
    std::optional<double> in = convertUnit(value, unit, p.unit, error);
    if (!in) {
      diags.error(at, what + ": " + error);
      return std::nullopt;
    }
    PlanBinding b;
    b.number = toSI(*in, p.unit);
    return b;
  };
  if (plain) {
    if (std::optional<double> d = parseNumber(s)) return number(*d, "");
  }
  // "<number> <unit>", e.g. "90 deg".
  const size_t space = s.find(' ');
  if (space != std::string::npos && space > 0) {
    if (std::optional<double> d = parseNumber(std::string_view(s).substr(0, space))) {
      std::string unit = s.substr(space + 1);
      unit.erase(0, unit.find_first_not_of(' '));
      if (findUnit(unit) == nullptr) {
        std::string best = didYouMean(unit, unitNames());
        diags.error(at, "unknown unit '" + unit + "'" +
                            (best.empty() ? "" : "; did you mean '" + best + "'?"));
        return std::nullopt;
      }
      return number(*d, unit);
    }
  }
  const SlotSpec* slot = slotOf(m, p);
  if ((p.kinds & kSymbolArg) != 0 || (p.kinds & kNumberArg) != 0) {
    if (const SymbolInfo* sym = catalog.findSymbol(s)) {
      if (sym->kind == SymbolInfo::Kind::Number) return number(sym->number, sym->unit);
      if ((p.kinds & kSymbolArg) == 0) {
        diags.error(at, what + " takes a number; '" + s + "' stands for a representation");
        return std::nullopt;
      }
      PlanBinding b;
      b.representation = sym->representation;
      b.field = sym->field;
      reps.insert(sym->representation);
      return b;
    }
  }
  if ((p.kinds & kRepresentationArg) != 0) {
    if (const RepresentationInfo* rep = catalog.findRepresentation(s)) {
      if (slot != nullptr && !slot->type.empty() && slot->type != rep->type) {
        diags.error(at, what + " takes a " + slot->type + "; '" + rep->name + "' is a " + rep->type);
        return std::nullopt;
      }
      PlanBinding b;
      b.representation = rep->name;
      reps.insert(rep->name);
      return b;
    }
  }
  std::vector<std::string> names;
  if ((p.kinds & kRepresentationArg) != 0) names = catalog.representationNames();
  if ((p.kinds & (kSymbolArg | kNumberArg)) != 0) {
    for (const auto& n : catalog.symbolNames()) names.push_back(n);
  }
  std::string best = didYouMean(s, names);
  std::string takes;
  if ((p.kinds & kNumberArg) != 0) takes = "a number";
  if ((p.kinds & kSymbolArg) != 0) takes += std::string(takes.empty() ? "" : " or ") + "a symbol";
  if ((p.kinds & kRepresentationArg) != 0)
    takes += std::string(takes.empty() ? "" : " or ") + "a representation";
  diags.error(at, what + " takes " + (takes.empty() ? "nothing" : takes) + "; '" + s +
                      "' is none" + (best.empty() ? "" : " (did you mean '" + best + "'?)"));
  return std::nullopt;
}

struct ReadInstance {
  PlanInstance instance;
  bool ok = true;
  bool explicit_id = false;
  Span id_span;
};

ReadInstance readInstance(Reader& r, const Catalog& catalog, const YAML::Node& node, Span at,
                          std::set<std::string>& reps) {
  ReadInstance out;
  PlanInstance& pi = out.instance;
  pi.role = PlanInstance::Role::Mission;
  MapView m(r, node, at, "an instance",
            {"behaviour", "id", "arguments", "reactive", "start", "period"});
  if (!m.isMap()) {
    out.ok = false;
    return out;
  }
  const BehaviourManifest* manifest = nullptr;
  if (m.require("behaviour")) {
    if (auto b = m.string("behaviour")) {
      manifest = catalog.findBehaviour(*b);
      if (manifest == nullptr) {
        m.fail(m.valueSpan("behaviour"), "unknown behaviour '" + *b + "'" +
                                             suggestion(*b, catalog.behaviourNames()));
      } else {
        pi.behaviour = manifest->name;
      }
    }
  }
  if (auto id = m.string("id")) {
    const Span where = m.valueSpan("id");
    if (id->empty() || id->size() > kMaxIdLength ||
        !std::all_of(id->begin(), id->end(), idChar)) {
      m.fail(where, "an instance id is 1 to " + std::to_string(kMaxIdLength) +
                        " letters, digits and '_', '#', '.', '/', '-'");
    } else {
      pi.id = *id;
      out.explicit_id = true;
      out.id_span = where;
    }
  }
  pi.reactive = m.boolean("reactive").value_or(true);
  pi.start_mode = m.choice<StartMode>("start", {{"on_trigger", StartMode::OnTrigger},
                                                {"immediate", StartMode::Immediate}})
                      .value_or(StartMode::OnTrigger);
  if (auto p = m.number("period", " (seconds)")) {
    if (!(*p > 0) || *p > 86400)
      m.fail(m.valueSpan("period"), "'period' must be more than 0 and at most 86400 s");
    else
      pi.period = *p;
  }
  if (manifest != nullptr && *pi.reactive && *pi.start_mode == StartMode::Immediate &&
      manifest->termination == Termination::Terminating) {
    m.fail(m.has("start") ? m.valueSpan("start") : m.where(),
           "'" + manifest->name + "' ends by itself: armed again at once after each end "
           "('reactive: true', 'start: immediate'), it would restart the moment it ends; "
           "start it 'on_trigger' or make it 'reactive: false'");
  }
  if (manifest != nullptr) {
    pi.arguments.resize(manifest->params.size());
    if (const YAML::Node* args = m.node("arguments"); args != nullptr && !args->IsNull()) {
      std::vector<std::string> names;
      for (const auto& p : manifest->params) names.push_back(p.name);
      MapView a(r, *args, m.valueSpan("arguments"), "the arguments of '" + manifest->name + "'",
                names);
      for (size_t k = 0; k < manifest->params.size(); ++k) {
        const YAML::Node* v = a.node(manifest->params[k].name);
        if (v == nullptr) continue;
        pi.arguments[k] = readArgument(r, catalog, *manifest, manifest->params[k], *v,
                                       a.valueSpan(manifest->params[k].name), reps);
        if (!pi.arguments[k]) a.spoil();
      }
      if (!a.ok()) m.spoil();
    }
  }
  out.ok = m.ok() && manifest != nullptr;
  return out;
}

}  // namespace

bool loadNetworkFile(const SourceFile& file, const Catalog& catalog, NetworkFile& out,
                     Diagnostics& diags, const NetworkFileLimits& limits) {
  out = NetworkFile{};
  const size_t errors_before = diags.errorCount();
  Reader r(file, diags);
  std::optional<YAML::Node> doc = loadDocument(r, "network file");
  if (!doc) return false;
  if (!doc->IsDefined() || doc->IsNull()) {
    diags.error(Span::at(0), "the network file is empty: it needs 'instances'");
    return false;
  }
  MapView top(r, *doc, Span::at(0), "a network file",
              {"version", "name", "description", "instances", "initialise", "until"});
  if (!top.isMap()) return false;
  if (auto v = top.number("version")) {
    if (*v != 1) top.fail(top.valueSpan("version"), "this executive reads network files of version 1");
  }
  if (auto n = top.string("name")) out.name = *n;
  if (auto d = top.string("description", true)) out.description = *d;
  std::set<std::string> reps;

  std::vector<ReadInstance> read;
  if (top.require("instances")) {
    auto items = top.list("instances");
    if (items.empty() && !top.listFailed())
      top.fail(top.valueSpan("instances"), "'instances' lists no instance");
    if (items.size() > limits.max_instances) {
      top.fail(items[limits.max_instances].second,
               "too many instances (more than " + std::to_string(limits.max_instances) + ")");
      items.resize(limits.max_instances);
    }
    for (const auto& [node, at] : items) read.push_back(readInstance(r, catalog, node, at, reps));
  }
  // Ids: the given ones first (each once), then the behaviour's name for
  // the rest, "#2", "#3", ... for repeats.
  std::map<std::string, Span> taken;
  for (auto& ri : read) {
    if (!ri.explicit_id) continue;
    auto [it, fresh] = taken.emplace(ri.instance.id, ri.id_span);
    if (!fresh) {
      Diagnostic& d = diags.error(ri.id_span, "instance id '" + ri.instance.id + "' is given twice");
      Diagnostics::note(d, it->second, "first given here");
      ri.ok = false;
    }
  }
  std::map<std::string, int> used;
  for (auto& ri : read) {
    if (ri.explicit_id || ri.instance.behaviour.empty()) continue;
    std::string id = ri.instance.behaviour;
    for (int& n = used[id]; taken.count(id) != 0;) id = ri.instance.behaviour + "#" + std::to_string(++n + 1);
    ri.instance.id = id;
    taken.emplace(id, Span{});
  }

  for (const auto& [node, at] : top.list("initialise")) {
    if (!node.IsScalar()) {
      diags.error(at, "'initialise' lists representation names, found " + Reader::describe(node));
      continue;
    }
    const RepresentationInfo* rep = catalog.findRepresentation(node.Scalar());
    if (rep == nullptr) {
      diags.error(at, "'" + node.Scalar() + "' is no representation of this robot" +
                          suggestion(node.Scalar(), catalog.representationNames()));
      continue;
    }
    if (std::find(out.initialise.begin(), out.initialise.end(), rep->name) != out.initialise.end()) {
      diags.error(at, "'" + rep->name + "' is listed twice in 'initialise'");
      continue;
    }
    out.initialise.push_back(rep->name);
    reps.insert(rep->name);
  }

  if (const YAML::Node* u = top.node("until"); u != nullptr) {
    if (!u->IsScalar()) {
      top.fail(top.valueSpan("until"), "'until' must be a condition written as text, found " +
                                           Reader::describe(*u));
    } else {
      ScalarText text(file, *u, top.valueSpan("until"));
      out.until = UntilParser(text, catalog, diags, reps).parse();
    }
  }

  for (auto& ri : read) {
    if (ri.ok) out.plan.instances.push_back(std::move(ri.instance));
  }
  out.plan.representations.assign(reps.begin(), reps.end());
  return diags.errorCount() == errors_before;
}

}  // namespace sstar::mission
