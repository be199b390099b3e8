// The catalog's two file formats (docs/catalog.md), read with yaml-cpp.
//
// yaml-cpp gives every node a Mark (byte offset, line, column), so problems
// are reported like the compiler's own: file:line:col with a caret. The
// reader never throws: a YAML syntax error becomes one diagnostic (yaml-cpp
// cannot go on after one), and every other problem is collected, so one run
// shows them all. Entries with problems of their own are left out of the
// catalog; the rest is added.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <string_view>

#include "sstar_mission/catalog.h"
#include "sstar_mission/lexer.h"
#include "yaml_reader.h"

namespace sstar::mission {

namespace {

using namespace yaml_reader;

// ---------------------------------------------------------------------------
// Units. units.cpp owns conversion; the catalog only needs to know the names
// and which dimension each measures, to check files before anything runs.

struct UnitInfo {
  const char* name;
  const char* dimension;  // "" = dimensionless
  bool si;                // the unit the runtime stores values of this dimension in
};

constexpr UnitInfo kUnits[] = {
    {"", "", true},
    {"m", "length", true},
    {"cm", "length", false},
    {"mm", "length", false},
    {"km", "length", false},
    {"rad", "angle", true},
    {"deg", "angle", false},
    {"s", "time", true},
    {"ms", "time", false},
    {"min", "time", false},
    {"m/s", "speed", true},
    {"cm/s", "speed", false},
    {"rad/s", "angular speed", true},
    {"deg/s", "angular speed", false},
};

const UnitInfo* findUnit(const std::string& name) {
  for (const auto& u : kUnits) {
    if (name == u.name) return &u;
  }
  return nullptr;
}

const char* siUnitOf(const std::string& dimension) {
  for (const auto& u : kUnits) {
    if (u.si && dimension == u.dimension) return u.name;
  }
  return "";
}

std::vector<std::string> unitNames() {
  std::vector<std::string> names;
  for (const auto& u : kUnits) {
    if (*u.name) names.emplace_back(u.name);
  }
  return names;
}

// ---------------------------------------------------------------------------
// Manifest files.

struct ParsedRepresentation {
  RepresentationInfo info;
  bool ok = true;
};

struct ParsedSlot {
  Span entry, name, default_rep, trigger;
};

struct ParsedParam {
  Span entry, name, slot, kinds, default_number;
};

struct ParsedBehaviour {
  BehaviourManifest manifest;
  bool ok = true;        // no problem of its own: it may join the catalog
  bool complete = true;  // its name, slots and parameters were all read
  Span entry, name, reactive, instant, period, duration, inputs_key;
  std::vector<ParsedSlot> inputs, outputs;
  std::vector<ParsedParam> params;
  std::vector<Span> incompatible;
};

std::optional<FieldInfo> readField(Reader& r, const YAML::Node& node, Span at) {
  MapView m(r, node, at, "a field", {"name", "type", "unit", "description"});
  if (!m.isMap()) return std::nullopt;
  FieldInfo f;
  if (auto s = m.name("name", true)) f.name = *s;
  // Left out, the type is undeclared (""): the compiler then checks less.
  if (auto t = m.choice<std::string>(
          "type", {{"bool", "bool"}, {"int", "int"}, {"double", "double"}, {"string", "string"}}))
    f.type = *t;
  if (auto u = m.string("unit")) {
    const UnitInfo* unit = findUnit(*u);
    if (!unit) {
      std::string hint = suggestion(*u, unitNames());
      m.fail(m.valueSpan("unit"),
             "unknown unit '" + *u + "'" +
                 (hint.empty() ? " (units: " + joinQuoted(unitNames()) + ")" : hint));
    } else if (!unit->si) {
      // Values reach the runtime in SI units (ParamSpec::unit), so that is
      // what representations hold; a field declared in another unit would
      // be compared at the wrong scale.
      m.fail(m.valueSpan("unit"), "a field's unit is the SI unit its value is stored in: '" + *u +
                                      "' measures " + unit->dimension + ", write '" +
                                      siUnitOf(unit->dimension) + "'");
    } else if (!u->empty() && (f.type == "bool" || f.type == "string")) {
      m.fail(m.valueSpan("unit"), "a " + f.type + " field cannot have a unit");
    } else {
      f.unit = *u;
    }
  }
  if (auto d = m.string("description", true)) f.description = *d;
  if (!m.ok()) return std::nullopt;
  return f;
}

ParsedRepresentation readRepresentation(Reader& r, const YAML::Node& node, Span at) {
  ParsedRepresentation p;
  MapView m(r, node, at, "a representation", {"name", "type", "role", "description", "fields"});
  if (!m.isMap()) {
    p.ok = false;
    return p;
  }
  if (auto s = m.name("name", true)) p.info.name = *s;
  p.info.where = m.valueSpan("name");
  if (auto t = m.string("type")) {
    if (t->empty())
      m.fail(m.valueSpan("type"), "'type' must not be empty (leave it out to use the name)");
    p.info.type = *t;
  }
  if (p.info.type.empty()) p.info.type = p.info.name;
  if (auto role =
          m.choice<RepresentationRole>("role", {{"sensor", RepresentationRole::Sensor},
                                                {"actuator", RepresentationRole::Actuator},
                                                {"internal", RepresentationRole::Internal}}))
    p.info.role = *role;
  if (auto d = m.string("description", true)) p.info.description = *d;
  std::map<std::string, Span> seen;
  for (const auto& [item, item_at] : m.list("fields")) {
    std::optional<FieldInfo> f = readField(r, item, item_at);
    if (!f) {
      m.spoil();
      continue;
    }
    auto [pos, fresh] = seen.emplace(f->name, item_at);
    if (!fresh) {
      Diagnostic& d = r.diags().error(
          item_at, "field '" + f->name + "' is declared twice in '" + p.info.name + "'");
      Diagnostics::note(d, pos->second, "first declared here");
      m.spoil();
      continue;
    }
    p.info.fields.push_back(std::move(*f));
  }
  p.ok = m.ok();
  return p;
}

bool readSlot(Reader& r, const YAML::Node& node, Span at, bool input, SlotSpec& slot,
              ParsedSlot& where) {
  MapView m(r, node, at, input ? "an input" : "an output",
            {"name", "type", "default", "trigger", "description"});
  if (!m.isMap()) return false;
  where.entry = m.where();
  if (m.require("name")) {
    if (auto s = m.string("name")) {
      if (s->empty()) m.fail(m.valueSpan("name"), "'name' must not be empty");
      slot.name = *s;
    }
  }
  where.name = m.valueSpan("name");
  if (auto t = m.string("type")) slot.type = *t;
  if (auto d = m.string("default")) slot.default_rep = *d;
  where.default_rep = m.valueSpan("default");
  // An output's trigger is read and left to validate(), whose message
  // explains why it cannot be.
  if (auto t = m.boolean("trigger")) slot.trigger = *t;
  where.trigger = m.keySpan("trigger");
  if (auto d = m.string("description", true)) slot.description = *d;
  return m.ok();
}

bool readParam(Reader& r, const YAML::Node& node, Span at, ParamSpec& param, ParsedParam& where) {
  MapView m(r, node, at, "a parameter",
            {"name", "slot", "kinds", "unit", "default", "description"});
  if (!m.isMap()) return false;
  where.entry = m.where();
  if (m.require("name")) {
    if (auto s = m.string("name")) {
      if (s->empty()) m.fail(m.valueSpan("name"), "'name' must not be empty");
      param.name = *s;
    }
  }
  where.name = m.valueSpan("name");
  param.slot = param.name;  // the usual case: a parameter named after its slot
  if (auto s = m.string("slot")) param.slot = *s;
  where.slot = m.has("slot") ? m.valueSpan("slot") : where.name;
  where.kinds = m.has("kinds") ? m.valueSpan("kinds") : where.entry;
  if (m.has("kinds")) {
    param.kinds = 0;
    const std::vector<std::pair<std::string, uint8_t>> kinds = {
        {"representation", kRepresentationArg}, {"number", kNumberArg}, {"symbol", kSymbolArg}};
    std::vector<std::string> words;
    for (const auto& k : kinds) words.push_back(k.first);
    for (const auto& [item, item_at] : m.list("kinds")) {
      bool found = false;
      if (item.IsScalar()) {
        for (const auto& [word, bit] : kinds) {
          if (item.Scalar() == word) {
            param.kinds |= bit;
            found = true;
          }
        }
      }
      if (!found) {
        std::string hint = item.IsScalar() ? suggestion(item.Scalar(), words) : "";
        m.fail(item_at, "unknown kind " + Reader::describe(item) +
                            (hint.empty() ? " (kinds: " + joinQuoted(words) + ")" : hint));
      }
    }
  }
  if (auto u = m.string("unit")) {
    if (findUnit(*u)) {
      param.unit = *u;
    } else {
      std::string hint = suggestion(*u, unitNames());
      m.fail(m.valueSpan("unit"),
             "unknown unit '" + *u + "'" +
                 (hint.empty() ? " (units: " + joinQuoted(unitNames()) + ")" : hint));
    }
  }
  if (auto d = m.number("default", " (in the parameter's unit)")) param.default_number = *d;
  where.default_number = m.keySpan("default");
  if (auto d = m.string("description", true)) param.description = *d;
  return m.ok();
}

/// Where a validate() message belongs, read from its wording (manifest.cpp):
/// the entry it names, else the behaviour's name.
Span locateProblem(const std::string& message, const ParsedBehaviour& b) {
  auto quoted = [&]() -> std::string {
    size_t open = message.find('\'');
    if (open == std::string::npos) return {};
    size_t close = message.find('\'', open + 1);
    return close == std::string::npos ? std::string() : message.substr(open + 1, close - open - 1);
  };
  auto startsWith = [&](std::string_view p) { return message.compare(0, p.size(), p) == 0; };
  auto has = [&](std::string_view p) { return message.find(p) != std::string::npos; };
  const BehaviourManifest& m = b.manifest;
  const std::string q = quoted();
  // The second of two same-named entries is the one in the wrong.
  auto second = [&](const auto& specs, const auto& spans, auto field) -> std::optional<Span> {
    int count = 0;
    for (size_t i = 0; i < specs.size() && i < spans.size(); ++i) {
      if (specs[i].*field == q && ++count == 2) return spans[i].entry;
    }
    return std::nullopt;
  };
  if (startsWith("parameter '")) {
    if (has("declared twice")) {
      if (auto s = second(m.params, b.params, &ParamSpec::name)) return *s;
    }
    for (size_t i = 0; i < m.params.size() && i < b.params.size(); ++i) {
      if (m.params[i].name != q) continue;
      if (has("binds input slot")) return b.params[i].slot;
      if (has("default number")) return b.params[i].default_number;
      if (has("accepts no kind")) return b.params[i].kinds;
      return b.params[i].entry;
    }
  } else if (startsWith("input slot '")) {
    if (has("declared twice")) {
      if (auto s = second(m.inputs, b.inputs, &SlotSpec::name)) return *s;
    }
    if (has("bound by two parameters")) {
      int count = 0;
      for (size_t i = 0; i < m.params.size() && i < b.params.size(); ++i) {
        if (m.params[i].slot == q && ++count == 2) return b.params[i].slot;
      }
    }
  } else if (startsWith("output slot '")) {
    if (has("declared twice")) {
      if (auto s = second(m.outputs, b.outputs, &SlotSpec::name)) return *s;
    }
    for (size_t i = 0; i < m.outputs.size() && i < b.outputs.size(); ++i) {
      if (m.outputs[i].name == q) return has("trigger") ? b.outputs[i].trigger : b.outputs[i].entry;
    }
  } else if (startsWith("the period")) {
    return b.period;
  } else if (startsWith("the duration estimate")) {
    return b.duration;
  } else if (startsWith("a reactive")) {
    return b.reactive;
  } else if (startsWith("an instant")) {
    return b.instant;
  } else if (startsWith("more than 63")) {
    return b.inputs_key;
  } else if (startsWith("an incompatible")) {
    for (size_t i = 0; i < m.incompatible.size() && i < b.incompatible.size(); ++i) {
      if (m.incompatible[i].empty()) return b.incompatible[i];
    }
  }
  return b.name;
}

ParsedBehaviour readBehaviour(Reader& r, const YAML::Node& node, Span at) {
  ParsedBehaviour p;
  BehaviourManifest& bm = p.manifest;
  MapView m(r, node, at, "a behaviour",
            {"name", "description", "termination", "start_mode", "reactive", "enumerated",
             "prohibits", "instant", "period", "duration_estimate", "incompatible", "inputs",
             "outputs", "params"});
  p.entry = m.where();
  if (!m.isMap()) {
    p.ok = false;
    return p;
  }
  if (auto s = m.name("name", true)) bm.name = *s;
  p.name = m.valueSpan("name");
  if (auto d = m.string("description", true)) bm.description = *d;
  // Whether the keys validate() combines were read; where one was not, its
  // default stands in, and what validate() says about the mix is not told.
  bool modes_ok = true;
  if (auto t = m.choice<Termination>("termination", {{"terminating", Termination::Terminating},
                                                     {"continuous", Termination::Continuous}})) {
    bm.termination = *t;
  } else {
    modes_ok = modes_ok && !m.has("termination");
  }
  if (auto s = m.choice<StartMode>("start_mode", {{"immediate", StartMode::Immediate},
                                                  {"on_trigger", StartMode::OnTrigger}})) {
    bm.start_mode = *s;
  } else {
    modes_ok = modes_ok && !m.has("start_mode");
  }
  for (auto [key, flag] : {std::pair<const char*, bool*>{"reactive", &bm.reactive},
                           {"enumerated", &bm.enumerated},
                           {"prohibits", &bm.prohibits},
                           {"instant", &bm.instant}}) {
    if (auto b = m.boolean(key)) {
      *flag = *b;
    } else {
      modes_ok = modes_ok && !m.has(key);
    }
  }
  p.reactive = m.keySpan("reactive");
  p.instant = m.keySpan("instant");
  p.period = m.valueSpan("period");
  p.duration = m.valueSpan("duration_estimate");
  p.inputs_key = m.keySpan("inputs");
  // Seconds in the file; bounded so that the conversion to nanoseconds
  // cannot overflow (a year is far beyond any behaviour's period).
  auto seconds_of = [&](const char* key) -> std::optional<Duration> {
    std::optional<double> s = m.number(key, " of seconds");
    if (!s) return std::nullopt;
    if (std::fabs(*s) > 365.0 * 24 * 3600) {
      m.fail(m.valueSpan(key), std::string("'") + key + "' is more than a year");
      return std::nullopt;
    }
    return seconds(*s);
  };
  bm.period = seconds_of("period");
  bm.duration_estimate = seconds_of("duration_estimate");
  for (const auto& [item, item_at] : m.list("incompatible")) {
    if (!item.IsScalar()) {
      m.fail(item_at, "an incompatible behaviour must be a name, found " + Reader::describe(item));
      continue;
    }
    bm.incompatible.push_back(item.Scalar());
    p.incompatible.push_back(item_at);
  }
  // Whether every slot and parameter was read: without one, validate()
  // would report what is missing as a mistake of the rest.
  bool parts_ok = true;
  for (bool input : {true, false}) {
    for (const auto& [item, item_at] : m.list(input ? "inputs" : "outputs")) {
      SlotSpec slot;
      ParsedSlot where;
      if (!readSlot(r, item, item_at, input, slot, where)) {
        m.spoil();
        parts_ok = false;
        continue;
      }
      (input ? bm.inputs : bm.outputs).push_back(std::move(slot));
      (input ? p.inputs : p.outputs).push_back(where);
    }
  }
  for (const auto& [item, item_at] : m.list("params")) {
    ParamSpec param;
    ParsedParam where;
    if (!readParam(r, item, item_at, param, where)) {
      m.spoil();
      parts_ok = false;
      continue;
    }
    bm.params.push_back(std::move(param));
    p.params.push_back(where);
  }
  p.ok = m.ok();
  if (bm.name.empty() || !parts_ok || m.listFailed() || r.exhausted()) {
    p.ok = false;
    p.complete = false;
    return p;
  }
  // validate() runs even when a plain key had a problem, so that a file's
  // independent mistakes all show in one run.
  for (const std::string& problem : bm.validate()) {
    const bool combines_modes =
        problem.rfind("a reactive", 0) == 0 || problem.rfind("an instant", 0) == 0;
    if (combines_modes && !modes_ok) continue;
    std::string message = "behaviour '" + bm.name + "': " + problem;
    for (size_t i = 0; i < bm.params.size(); ++i) {
      const std::string& slot = bm.params[i].slot;
      if (problem.find("binds input slot '" + slot + "'") == std::string::npos) continue;
      if (bm.outputIndex(slot) >= 0) {
        message += " ('" + slot + "' is an output; a parameter binds an input)";
      } else {
        std::vector<std::string> names;
        for (const auto& in : bm.inputs) names.push_back(in.name);
        message += suggestion(slot, names);
      }
      break;
    }
    r.diags().error(locateProblem(problem, p), message);
    p.ok = false;
  }
  if (p.ok && bm.start_mode == StartMode::OnTrigger) {
    bool any = false;
    for (const auto& in : bm.inputs) any = any || in.trigger;
    if (!any) {
      r.diags().warning(m.valueSpan("start_mode"),
                        "behaviour '" + bm.name +
                            "' starts on a trigger but has no trigger input, so it never starts");
    }
  }
  return p;
}

/// Checks what a behaviour names against the whole catalog (the file's
/// representations are in it by now) and writes the names found by key as
/// they are declared, so the runtime, which matches exact names, finds them.
bool resolveBehaviour(Reader& r, const Catalog& catalog, ParsedBehaviour& p,
                      const std::vector<std::string>& file_behaviours,
                      const std::map<std::string, std::string>& broken_representations) {
  BehaviourManifest& bm = p.manifest;
  bool ok = true;
  std::vector<std::string> known = catalog.representationNames();
  for (const auto& [key, name] : broken_representations) known.push_back(name);
  for (bool input : {true, false}) {
    auto& slots = input ? bm.inputs : bm.outputs;
    auto& spans = input ? p.inputs : p.outputs;
    for (size_t i = 0; i < slots.size(); ++i) {
      SlotSpec& s = slots[i];
      if (s.default_rep.empty()) continue;
      const RepresentationInfo* rep = catalog.findRepresentation(s.default_rep);
      if (!rep && broken_representations.count(representationKey(s.default_rep)) != 0) {
        ok = false;  // declared in the file, with problems reported there
        continue;
      }
      if (!rep) {
        r.diags().error(spans[i].default_rep,
                        "the default of " + std::string(input ? "input" : "output") + " '" +
                            s.name + "' of '" + bm.name + "' is '" + s.default_rep +
                            "', which is not a representation of the catalog" +
                            suggestion(s.default_rep, known));
        ok = false;
        continue;
      }
      s.default_rep = rep->name;
      if (!s.type.empty() && s.type != rep->type) {
        Diagnostic& d =
            r.diags().error(spans[i].default_rep, "the default of '" + s.name + "' of '" + bm.name +
                                                      "' is '" + rep->name + "', a '" + rep->type +
                                                      "', but the slot needs a '" + s.type + "'");
        if (rep->where.end > 0)
          Diagnostics::note(d, rep->where, "'" + rep->name + "' is declared here");
        ok = false;
      }
    }
  }
  for (size_t i = 0; i < bm.params.size(); ++i) {
    const ParamSpec& param = bm.params[i];
    const int slot = bm.inputIndex(param.slot);
    if (slot < 0 || !(param.kinds & kNumberArg)) continue;
    // A number reaches the behaviour as a SimpleRepresentation, whose type
    // the runtime checks against the slot's.
    const std::string& type = bm.inputs[static_cast<size_t>(slot)].type;
    if (!type.empty() && type != "number") {
      r.diags().error(p.params[i].kinds,
                      "parameter '" + param.name + "' of '" + bm.name +
                          "' accepts numbers, which are representations of type 'number', but "
                          "its slot '" +
                          param.slot + "' needs a '" + type + "'");
      ok = false;
    }
  }
  std::vector<std::string> names = catalog.behaviourNames();
  names.insert(names.end(), file_behaviours.begin(), file_behaviours.end());
  for (size_t i = 0; i < bm.incompatible.size(); ++i) {
    std::string& other = bm.incompatible[i];
    if (other.empty()) continue;
    if (std::find(names.begin(), names.end(), other) != names.end()) continue;
    std::string found;
    for (const auto& n : names) {
      if (behaviourKey(n) == behaviourKey(other)) found = n;
    }
    if (!found.empty()) {
      other = found;
    } else {
      // Another package may provide it, so this does not stop the load.
      r.diags().warning(p.incompatible[i], "'" + bm.name + "' is incompatible with '" + other +
                                               "', which is not a behaviour of the catalog" +
                                               suggestion(other, names));
    }
  }
  return ok;
}

}  // namespace

bool loadManifestFile(const SourceFile& file, Catalog& into, Diagnostics& diags) {
  const size_t errors_before = diags.errorCount();
  try {
    Reader r(file, diags);
    std::optional<YAML::Node> doc = loadDocument(r, "manifest file");
    if (!doc) return false;
    if (doc->IsNull()) return diags.errorCount() == errors_before;
    MapView top(r, *doc, Span::at(0), "a manifest file",
                {"default_behaviour", "representations", "behaviours"});
    if (!top.isMap()) return false;

    // Representations first: behaviours refer to them.
    std::map<std::string, Span> rep_names;
    std::map<std::string, std::pair<std::string, Span>> rep_keys;
    std::map<std::string, std::string> broken_reps;  // key -> name
    for (const auto& [item, item_at] : top.list("representations")) {
      if (r.exhausted()) break;
      ParsedRepresentation p = readRepresentation(r, item, item_at);
      if (!p.ok) {
        if (!p.info.name.empty()) broken_reps.emplace(representationKey(p.info.name), p.info.name);
        continue;
      }
      const RepresentationInfo& info = p.info;
      if (auto seen = rep_names.find(info.name); seen != rep_names.end()) {
        Diagnostic& d =
            diags.error(info.where, "representation '" + info.name + "' is declared twice");
        Diagnostics::note(d, seen->second, "first declared here");
        continue;
      }
      const std::string key = representationKey(info.name);
      if (auto seen = rep_keys.find(key); seen != rep_keys.end()) {
        Diagnostic& d =
            diags.error(info.where, "representation '" + info.name +
                                        "' cannot be told apart from '" + seen->second.first +
                                        "' (spaces, case, '_' and an "
                                        "'R_' prefix are ignored in names)");
        Diagnostics::note(d, seen->second.second, "'" + seen->second.first + "' is declared here");
        continue;
      }
      const RepresentationInfo* existing = into.findRepresentation(info.name);
      if (existing && existing->name != info.name) {
        diags.error(info.where, "representation '" + info.name + "' cannot be told apart from '" +
                                    existing->name + "', already in the catalog");
        continue;
      }
      rep_names.emplace(info.name, info.where);
      rep_keys.emplace(key, std::make_pair(info.name, info.where));
      into.addRepresentation(std::move(p.info));
    }

    std::vector<ParsedBehaviour> behaviours;
    std::vector<std::string> names;
    std::map<std::string, size_t> by_name, by_key;
    for (const auto& [item, item_at] : top.list("behaviours")) {
      if (r.exhausted()) break;
      ParsedBehaviour p = readBehaviour(r, item, item_at);
      const std::string& name = p.manifest.name;
      if (name.empty()) continue;  // reported; nothing to compare
      if (auto seen = by_name.find(name); seen != by_name.end()) {
        Diagnostic& d = diags.error(p.name, "behaviour '" + name + "' is declared twice");
        Diagnostics::note(d, behaviours[seen->second].name, "first declared here");
        continue;
      }
      const std::string key = behaviourKey(name);
      if (auto seen = by_key.find(key); seen != by_key.end()) {
        const ParsedBehaviour& first = behaviours[seen->second];
        Diagnostic& d = diags.error(
            p.name, "behaviour '" + name + "' cannot be told apart from '" + first.manifest.name +
                        "' (spaces, case, '_', a 'B_' prefix and a 'Behaviour' suffix are "
                        "ignored in names)");
        Diagnostics::note(d, first.name, "'" + first.manifest.name + "' is declared here");
        continue;
      }
      const BehaviourManifest* existing = into.findBehaviour(name);
      if (existing && existing->name != name) {
        diags.error(p.name, "behaviour '" + name + "' cannot be told apart from '" +
                                existing->name + "', already in the catalog");
        continue;
      }
      by_name.emplace(name, behaviours.size());
      by_key.emplace(key, behaviours.size());
      names.push_back(name);
      behaviours.push_back(std::move(p));
    }
    for (ParsedBehaviour& p : behaviours) {
      // Broken behaviours are checked too, for the problems they have besides.
      if (!p.complete) continue;
      const bool resolved = resolveBehaviour(r, into, p, names, broken_reps);
      if (p.ok && resolved) into.addBehaviour(std::move(p.manifest));
    }

    if (top.has("default_behaviour") && !r.exhausted()) {
      if (auto d = top.name("default_behaviour", false)) {
        // A behaviour of this file that had problems still counts as
        // declared, so the only message is the one about the behaviour (and
        // the default stays unset, as that behaviour is not in the catalog).
        const BehaviourManifest* b = into.findBehaviour(*d);
        bool declared = b != nullptr;
        for (const auto& n : names) declared = declared || behaviourKey(n) == behaviourKey(*d);
        if (b) {
          into.default_behaviour = b->name;
        } else if (!declared) {
          std::vector<std::string> all = into.behaviourNames();
          all.insert(all.end(), names.begin(), names.end());
          diags.error(top.valueSpan("default_behaviour"),
                      "the default behaviour '" + *d + "' is not a behaviour of the catalog" +
                          suggestion(*d, all));
        }
      }
    }
  } catch (const std::exception& e) {
    // yaml-cpp's own accessors are not used in a way that throws, but an
    // allocation can fail; the contract is to report, not to throw.
    diags.error(Span::at(0), std::string("cannot read the manifest file: ") + e.what());
  } catch (...) {
    diags.error(Span::at(0), "cannot read the manifest file");
  }
  return diags.errorCount() == errors_before;
}

bool loadSymbolFile(const SourceFile& file, Catalog& into, Diagnostics& diags) {
  const size_t errors_before = diags.errorCount();
  try {
    Reader r(file, diags);
    std::optional<YAML::Node> doc = loadDocument(r, "symbol file");
    if (!doc) return false;
    if (doc->IsNull()) return diags.errorCount() == errors_before;
    MapView top(r, *doc, Span::at(0), "a symbol file", {"symbols"});
    if (!top.isMap()) return false;
    // Without representations (a symbol file read on its own) there is
    // nothing to check references against, and nothing is reported.
    const bool check_refs = !into.representations().empty();
    std::map<std::string, Span> seen_names;
    for (const auto& [item, item_at] : top.list("symbols")) {
      if (r.exhausted()) break;
      MapView m(r, item, item_at, "a symbol",
                {"name", "representation", "field", "number", "unit", "description"});
      if (!m.isMap()) continue;
      SymbolInfo s;
      if (auto n = m.name("name", true)) s.name = *n;
      s.where = m.valueSpan("name");
      if (auto d = m.string("description", true)) s.description = *d;
      std::optional<std::string> unit = m.string("unit");
      const UnitInfo* unit_info = nullptr;
      if (unit) {
        unit_info = findUnit(*unit);
        if (!unit_info) {
          std::string hint = suggestion(*unit, unitNames());
          m.fail(m.valueSpan("unit"),
                 "unknown unit '" + *unit + "'" +
                     (hint.empty() ? " (units: " + joinQuoted(unitNames()) + ")" : hint));
        }
      }
      if (m.has("number")) {
        s.kind = SymbolInfo::Kind::Number;
        for (const char* other : {"representation", "field"}) {
          if (m.has(other)) {
            m.fail(m.keySpan(other), std::string("a symbol is a number or names a "
                                                 "representation, not both: drop '") +
                                         other + "' or 'number'");
          }
        }
        if (auto v = m.number("number")) s.number = *v;
        if (unit_info) s.unit = *unit;
      } else if (m.has("representation") || m.has("field")) {
        s.kind = m.has("field") ? SymbolInfo::Kind::Field : SymbolInfo::Kind::Representation;
        if (!m.has("representation")) {
          m.fail(m.keySpan("field"), "a field symbol needs a 'representation'");
        } else if (auto rep = m.string("representation")) {
          if (rep->empty())
            m.fail(m.valueSpan("representation"), "'representation' must not be empty");
          s.representation = *rep;
        }
        if (auto f = m.string("field")) {
          if (f->empty()) m.fail(m.valueSpan("field"), "'field' must not be empty");
          s.field = *f;
        }
        if (s.kind == SymbolInfo::Kind::Representation && unit) {
          m.fail(m.keySpan("unit"),
                 "a symbol that stands for a whole representation has no unit (units belong "
                 "to fields and numbers)");
        }
        const RepresentationInfo* rep =
            s.representation.empty() ? nullptr : into.findRepresentation(s.representation);
        if (check_refs && !s.representation.empty() && !rep) {
          m.fail(m.valueSpan("representation"),
                 "unknown representation '" + s.representation + "'" +
                     suggestion(s.representation, into.representationNames()));
        }
        if (rep) s.representation = rep->name;
        if (rep && !s.field.empty()) {
          const FieldInfo* field = nullptr;
          std::vector<std::string> fields;
          for (const auto& f : rep->fields) {
            fields.push_back(f.name);
            if (f.name == s.field) field = &f;
          }
          if (!field) {
            std::string hint = suggestion(s.field, fields);
            m.fail(m.valueSpan("field"),
                   "representation '" + rep->name + "' has no field '" + s.field + "'" +
                       (hint.empty() ? " (its fields: " + joinQuoted(fields) + ")" : hint));
          } else if (!unit) {
            s.unit = field->unit;
          } else if (unit_info) {
            const UnitInfo* field_unit = findUnit(field->unit);
            const std::string dim = field_unit ? field_unit->dimension : "";
            if (dim != unit_info->dimension) {
              const std::string what =
                  dim.empty() ? "has no unit" : "is in " + field->unit + " (a " + dim + ")";
              m.fail(m.valueSpan("unit"),
                     "unit '" + *unit + "'" +
                         (*unit_info->dimension ? std::string(" measures ") + unit_info->dimension
                                                : std::string(" is dimensionless")) +
                         ", but field '" + rep->name + "." + field->name + "' " + what);
            } else {
              s.unit = *unit;
            }
          }
        } else if (unit_info) {
          s.unit = *unit;
        }
      } else {
        m.fail(m.where(),
               "a symbol needs a 'representation' (with an optional 'field') or a "
               "'number'");
      }
      if (s.name.empty()) continue;  // reported; nothing to compare
      if (auto seen = seen_names.find(s.name); seen != seen_names.end()) {
        Diagnostic& d = diags.error(s.where, "symbol '" + s.name + "' is declared twice");
        Diagnostics::note(d, seen->second, "first declared here");
        continue;
      }
      seen_names.emplace(s.name, s.where);
      if (m.ok()) into.addSymbol(std::move(s));
    }
  } catch (const std::exception& e) {
    diags.error(Span::at(0), std::string("cannot read the symbol file: ") + e.what());
  } catch (...) {
    diags.error(Span::at(0), "cannot read the symbol file");
  }
  return diags.errorCount() == errors_before;
}

}  // namespace sstar::mission
