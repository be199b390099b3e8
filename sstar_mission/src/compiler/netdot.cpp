// writeNetworkDot: a NetworkPlan drawn in the thesis's figure-7/13 style.
//
//   behaviours            hexagons "<id>\n<type>"; supporting and default
//                         behaviours grey-filled and marked "(supporting)" /
//                         "(default)"; while-ensure behaviours bold hexagons
//                         "W <label>" with their predicate and inhibition list
//   pseudo-behaviours     small circles "S" / "E" (the mission's own: double
//                         circles); cancel markers small grey circles "C"
//   representations       boxes (pale yellow; sensors and actuators khaki);
//                         numbers are boxes "<id>/<param> = value"
//   status                green box "status/<id>" attached to its behaviour,
//   representations       drawn only for instances a temporal rule reads
//                         (as figure 13 does), to keep the picture readable
//   reads                 thin arrow representation -> behaviour, thick
//                         (bold) when the slot is a trigger
//   writes                thin arrow behaviour -> representation
//   inhibitions           dashed red arrows behaviour -> behaviour
//   temporal rules        dotted coloured arrows from the sources' status
//                         boxes to the targets, labelled "<event>→<action>"
//                         (blue activate, orange stop, purple violation);
//                         a rule with several sources or targets goes through
//                         a small junction point
//
// Graphviz names are i<k> (instance k of the plan), s<k> (its status),
// r<k> (representation k in order of first use), j<k> (rule k's junction)
// and t<k> (an "every instance of a type" node, for fan-outs too large to
// draw one by one), so the output depends only on the plan and the catalog.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <system_error>
#include <tuple>
#include <unordered_map>

#include "sstar_core/registry.h"
#include "sstar_mission/netplan.h"
#include "sstar_mission/units.h"

namespace sstar::mission {

namespace {

// More instances of one type than this are inhibited through one node
// standing for all of them, so the output stays linear in the plan's size.
constexpr size_t kMaxInhibitionFanout = 64;

std::string formatNumber(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  if (r.ec != std::errc()) return "0";
  return std::string(buf, r.ptr);
}

// DOT strings are quoted as the graph export quotes them.
std::string q(std::string_view s) { return ir::dotQuote(s); }

// Six significant digits, for labels (tooltips carry the exact value).
std::string shortNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string joined(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const auto& s : items) {
    if (!out.empty()) out += sep;
    out += s;
  }
  return out;
}

const char* eventWord(sstar::RuleEvent e) {
  switch (e) {
    case sstar::RuleEvent::Started:
      return "started";
    case sstar::RuleEvent::Ended:
      return "ended";
    case sstar::RuleEvent::Succeeded:
      return "succeeded";
    case sstar::RuleEvent::Failed:
      return "failed";
  }
  return "?";
}

const char* actionWord(sstar::RuleAction a) {
  switch (a) {
    case sstar::RuleAction::Activate:
      return "activate";
    case sstar::RuleAction::Stop:
      return "stop";
    case sstar::RuleAction::Violation:
      return "violation";
  }
  return "?";
}

const char* actionColour(sstar::RuleAction a) {
  switch (a) {
    case sstar::RuleAction::Activate:
      return "blue3";
    case sstar::RuleAction::Stop:
      return "darkorange3";
    case sstar::RuleAction::Violation:
      return "purple";
  }
  return "black";
}

bool isPseudoType(const std::string& type) {
  return type == sstar::kStartBehaviour || type == sstar::kEndBehaviour ||
         type == sstar::kWhileEnsureBehaviour;
}

void fieldLeaves(const ir::Expr& e, std::vector<const ir::Expr*>& out) {
  if (e.op == ir::Expr::Op::Field) out.push_back(&e);
  for (const auto& c : e.children) fieldLeaves(c, out);
}

class NetDotWriter {
 public:
  NetDotWriter(std::ostream& os, const NetworkPlan& plan, const Catalog& catalog)
      : os_(os), plan_(plan), catalog_(catalog) {}

  void write() {
    const auto& instances = plan_.instances;
    for (size_t k = 0; k < instances.size(); ++k) {
      index_.emplace(instances[k].id, k);  // a repeated id keeps its first instance
      by_type_[instances[k].behaviour].push_back(k);
    }
    status_read_.assign(instances.size(), false);
    for (const auto& r : plan_.rules) {
      for (const auto& s : r.sources) {
        if (auto k = find(s)) status_read_[*k] = true;
      }
    }
    for (size_t k = 0; k < instances.size(); ++k) slots(k);

    os_ << "// The behaviour network of a mission plan (sstar_mission writeNetworkDot).\n"
           "// Hexagons: behaviours (grey: supporting/default; bold: while-ensure).\n"
           "// Circles: S/E pseudo-behaviours, grey C: cancel markers. Boxes:\n"
           "// representations; green boxes: status representations, drawn only for\n"
           "// instances some temporal rule reads. Thin arrows: reads and writes;\n"
           "// bold: trigger; dashed red: inhibition; dotted coloured, labelled:\n"
           "// temporal rules (blue activate, orange stop, purple violation).\n";
    os_ << "digraph sstar_network {\n";
    std::string title = "behaviour network: " + std::to_string(instances.size()) + " instances, " +
                        std::to_string(plan_.rules.size()) + " rules";
    if (plan_.removed_pseudo > 0) {
      title += ", " + std::to_string(plan_.removed_pseudo) + " pseudo-behaviours removed";
    }
    os_ << "  label=" << q(title) << ";\n";
    os_ << "  labelloc=t;\n  rankdir=LR;\n  outputorder=edgesfirst;\n"
           "  fontname=\"Helvetica\";\n";
    os_ << "  node [fontname=\"Helvetica\", fontsize=10];\n";
    os_ << "  edge [fontname=\"Helvetica\", fontsize=8];\n";

    os_ << "  // behaviours\n";
    for (size_t k = 0; k < instances.size(); ++k) instanceNode(k);
    os_ << "  // status representations (only those a rule reads)\n";
    for (size_t k = 0; k < instances.size(); ++k) {
      if (!status_read_[k]) continue;
      const std::string& id = instances[k].id;
      os_ << "  s" << k << " [shape=box, style=filled, fillcolor=palegreen, fontsize=8, "
          << "height=0.2, margin=\"0.05,0.02\", label=" << q("status/" + id)
          << ", tooltip=" << q(id + "/status: the status representation of " + id) << "];\n";
      os_ << "  i" << k << " -> s" << k
          << " [dir=none, color=darkgreen, weight=8, tooltip=" << q(id + " writes its status")
          << "];\n";
      os_ << "  { rank=same; i" << k << "; s" << k << "; }\n";
    }
    os_ << "  // representations\n";
    for (size_t r = 0; r < reps_.size(); ++r) repNode(r);
    os_ << "  // reads and writes\n";
    for (const auto& e : data_) dataEdge(e);
    os_ << "  // inhibitions\n";
    inhibitions();
    os_ << "  // temporal rules\n";
    for (size_t k = 0; k < plan_.rules.size(); ++k) rule(k);
    os_ << "}\n";
  }

 private:
  struct Rep {
    std::string label;
    std::string tooltip;
    const char* fill = "lightyellow";
  };
  struct Data {
    size_t instance = 0;
    size_t rep = 0;
    bool write = false;  // behaviour -> representation
    bool trigger = false;
    std::vector<std::string> slots;
    std::vector<std::string> fields;
  };

  std::optional<size_t> find(const std::string& id) const {
    auto it = index_.find(id);
    if (it == index_.end()) return std::nullopt;
    return it->second;
  }
  /// An instance a rule names by index; none if out of range (a hand-built plan).
  std::optional<size_t> find(uint32_t k) const {
    if (k >= plan_.instances.size()) return std::nullopt;
    return k;
  }
  /// The ids of the instances a rule names ("#k" for a dangling index).
  std::string idsOf(const IndexList& ks) const {
    std::vector<std::string> ids;
    for (uint32_t k : ks) {
      ids.push_back(k < plan_.instances.size() ? plan_.instances[k].id : "#" + std::to_string(k));
    }
    return joined(ids);
  }

  const BehaviourManifest* manifestOf(const PlanInstance& i) const {
    if (isPseudoType(i.behaviour)) return nullptr;
    if (i.role == PlanInstance::Role::Pseudo || i.role == PlanInstance::Role::Cancel ||
        i.role == PlanInstance::Role::WhileEnsure)
      return nullptr;
    return catalog_.findBehaviour(i.behaviour);
  }

  size_t namedRep(const std::string& name) {
    auto it = rep_index_.find(name);
    if (it != rep_index_.end()) return it->second;
    Rep r;
    r.label = name;
    r.tooltip = "representation " + name;
    if (const RepresentationInfo* info = catalog_.findRepresentation(name)) {
      if (!info->type.empty()) r.tooltip += " (" + info->type + ")";
      if (info->role == RepresentationRole::Sensor) {
        r.fill = "khaki";
        r.tooltip += ", sensor";
      } else if (info->role == RepresentationRole::Actuator) {
        r.fill = "khaki";
        r.tooltip += ", actuator";
      }
      if (!info->description.empty()) r.tooltip += ": " + info->description;
    }
    rep_index_.emplace(name, reps_.size());
    reps_.push_back(std::move(r));
    return reps_.size() - 1;
  }

  /// A number bound to a parameter (a SimpleRepresentation "<id>/<param>").
  /// `si` is the value the runtime gets; the label also shows it in the
  /// parameter's unit when that is not the SI one (0.1 (10 cm)).
  size_t numberRep(const std::string& id, const std::string& param, double si,
                   const std::string& unit, bool is_default) {
    const std::string name = id + "/" + param;
    // Keyed apart from named representations: a number is its instance's own.
    const std::string key = std::string("\x01") + name;
    auto it = rep_index_.find(key);
    if (it != rep_index_.end()) return it->second;
    Rep r;
    r.label = name + " = " + shortNumber(si);
    const UnitInfo* u = findUnit(unit);
    if (u != nullptr && u->to_si != 1.0 && u->to_si != 0.0) {
      r.label += " (" + shortNumber(si / u->to_si) + " " + unit + ")";
    }
    r.tooltip = name + ": the number " + formatNumber(si) +
                (is_default ? " (the parameter's default)" : " (from the mission)");
    rep_index_.emplace(key, reps_.size());
    reps_.push_back(std::move(r));
    return reps_.size() - 1;
  }

  void link(size_t instance, size_t rep, bool write, const std::string& slot,
            const std::string& field, bool trigger) {
    const auto key = std::make_tuple(instance, rep, write);
    auto it = data_index_.find(key);
    size_t at;
    if (it == data_index_.end()) {
      at = data_.size();
      data_index_.emplace(key, at);
      Data d;
      d.instance = instance;
      d.rep = rep;
      d.write = write;
      data_.push_back(std::move(d));
    } else {
      at = it->second;
    }
    Data& d = data_[at];
    d.trigger = d.trigger || trigger;
    if (!slot.empty() && std::find(d.slots.begin(), d.slots.end(), slot) == d.slots.end())
      d.slots.push_back(slot);
    if (!field.empty() && std::find(d.fields.begin(), d.fields.end(), field) == d.fields.end())
      d.fields.push_back(field);
  }

  /// The representations instance k reads and writes.
  void slots(size_t k) {
    const PlanInstance& inst = plan_.instances[k];
    if (inst.predicate) {
      std::vector<const ir::Expr*> leaves;
      fieldLeaves(*inst.predicate, leaves);
      for (const ir::Expr* e : leaves) {
        if (e->representation.empty()) continue;
        link(k, namedRep(e->representation), false, "predicate", e->field, false);
      }
    }
    const BehaviourManifest* m = manifestOf(inst);
    if (m == nullptr) {
      // Unknown type (a hand-built plan): its bound arguments still are reads.
      for (size_t a = 0; a < inst.arguments.size(); ++a) {
        const auto& b = inst.arguments[a];
        if (!b) continue;
        const std::string param = "argument " + std::to_string(a + 1);
        if (b->number) {
          link(k, numberRep(inst.id, std::to_string(a + 1), *b->number, "", false), false, param,
               "", false);
        } else if (!b->representation.empty()) {
          link(k, namedRep(b->representation), false, param, b->field, false);
        }
      }
      return;
    }
    auto slot = [&](const SlotSpec& s, bool write) {
      // A binding overrides the slot of its parameter.
      for (size_t p = 0; p < m->params.size(); ++p) {
        if (m->params[p].slot != s.name) continue;
        const ParamSpec& param = m->params[p];
        if (p < inst.arguments.size() && inst.arguments[p]) {
          const PlanBinding& b = *inst.arguments[p];
          if (b.number) {
            link(k, numberRep(inst.id, param.name, *b.number, param.unit, false), write, s.name, "",
                 s.trigger);
            return;
          }
          if (!b.representation.empty()) {
            link(k, namedRep(b.representation), write, s.name, b.field, s.trigger);
            return;
          }
        }
        if (s.default_rep.empty() && param.default_number) {
          const double si = toSI(*param.default_number, param.unit);
          link(k, numberRep(inst.id, param.name, si, param.unit, true), write, s.name, "",
               s.trigger);
          return;
        }
        break;
      }
      if (!s.default_rep.empty()) link(k, namedRep(s.default_rep), write, s.name, "", s.trigger);
    };
    for (const auto& s : m->inputs) slot(s, false);
    for (const auto& s : m->outputs) slot(s, true);
  }

  void instanceNode(size_t k) {
    const PlanInstance& i = plan_.instances[k];
    const bool known = manifestOf(i) != nullptr;
    std::string tooltip = i.id + ": " + i.behaviour + " (" + roleName(i.role) + ")";
    os_ << "  i" << k << " [";
    switch (i.role) {
      case PlanInstance::Role::Pseudo: {
        const bool mission = i.id == plan_.mission_start || i.id == plan_.mission_end;
        const char* letter = i.behaviour == sstar::kStartBehaviour ? "S"
                             : i.behaviour == sstar::kEndBehaviour ? "E"
                                                                   : "?";
        os_ << "shape=" << (mission ? "doublecircle" : "circle")
            << ", fixedsize=true, width=0.3, label=\"" << letter << "\"";
        break;
      }
      case PlanInstance::Role::Cancel:
        os_ << "shape=circle, fixedsize=true, width=0.22, style=filled, fillcolor=grey70, "
               "color=grey45, fontcolor=grey25, fontsize=7, label=\"C\"";
        tooltip = i.id + ": cancel marker (activated when its group is stopped)";
        break;
      case PlanInstance::Role::WhileEnsure: {
        std::string label = i.label.empty() ? "W" : "W " + i.label;
        if (i.id != i.label) label += "\n" + i.id;
        if (i.predicate) {
          label += "\nevery " + formatNumber(i.period.value_or(0.1)) +
                   " s: " + ir::exprText(*i.predicate);
        }
        std::vector<std::string> inhibits = i.incompatible_types;
        for (const auto& id : i.incompatible_instances) inhibits.push_back(id);
        if (!inhibits.empty()) label += "\ninhibits: " + joined(inhibits);
        os_ << "shape=hexagon, style=\"filled,bold\", fillcolor=lavender, label=" << q(label);
        break;
      }
      case PlanInstance::Role::Supporting:
      case PlanInstance::Role::Default: {
        std::string label = i.id == i.behaviour ? i.id : i.id + "\n" + i.behaviour;
        label += i.role == PlanInstance::Role::Supporting ? "\n(supporting)" : "\n(default)";
        os_ << "shape=hexagon, style=\""
            << (i.role == PlanInstance::Role::Default ? "filled,dashed" : "filled")
            << "\", fillcolor=lightgrey, label=" << q(label);
        break;
      }
      case PlanInstance::Role::Mission:
        os_ << "shape=hexagon, style=filled, fillcolor=lightblue1, label="
            << q(i.id + "\n" + i.behaviour);
        break;
    }
    if (!known &&
        (i.role == PlanInstance::Role::Mission || i.role == PlanInstance::Role::Supporting ||
         i.role == PlanInstance::Role::Default)) {
      os_ << ", color=red";
      tooltip += "; not in the catalog";
    }
    os_ << ", tooltip=" << q(tooltip) << "];\n";
  }

  void repNode(size_t r) {
    const Rep& rep = reps_[r];
    os_ << "  r" << r << " [shape=box, style=filled, fillcolor=" << rep.fill
        << ", label=" << q(rep.label) << ", tooltip=" << q(rep.tooltip) << "];\n";
  }

  void dataEdge(const Data& d) {
    const std::string& id = plan_.instances[d.instance].id;
    const std::string& rep = reps_[d.rep].label;
    const std::string slots = joined(d.slots);
    os_ << "  ";
    if (d.write) {
      os_ << "i" << d.instance << " -> r" << d.rep
          << " [tooltip=" << q(id + " writes " + rep + (slots.empty() ? "" : " (" + slots + ")"));
    } else {
      os_ << "r" << d.rep << " -> i" << d.instance << " [";
      if (d.trigger) os_ << "style=bold, penwidth=2.5, ";
      os_ << "tooltip="
          << q(id + (d.trigger ? " is triggered by " : " reads ") + rep +
               (slots.empty() ? "" : " (" + slots + ")"));
    }
    if (!d.fields.empty()) {
      std::string label;
      for (const auto& f : d.fields) label += (label.empty() ? "." : ", .") + f;
      os_ << ", label=" << q(label);
    }
    os_ << "];\n";
  }

  void inhibitions() {
    std::set<std::pair<size_t, std::string>> drawn;  // (from, "i<k>" or "t<k>")
    std::map<std::string, size_t> every;             // type -> t<k>
    auto edge = [&](size_t from, const std::string& to, const std::string& tooltip) {
      if (!drawn.emplace(from, to).second) return;
      os_ << "  i" << from << " -> " << to
          << " [style=dashed, color=red, constraint=false, tooltip=" << q(tooltip) << "];\n";
    };
    for (size_t k = 0; k < plan_.instances.size(); ++k) {
      const PlanInstance& inst = plan_.instances[k];
      std::vector<std::string> types;
      if (const BehaviourManifest* m = manifestOf(inst)) types = m->incompatible;
      for (const auto& t : inst.incompatible_types) {
        if (std::find(types.begin(), types.end(), t) == types.end()) types.push_back(t);
      }
      for (const auto& t : types) {
        auto it = by_type_.find(t);
        if (it == by_type_.end()) continue;  // no instance of that type in the network
        const std::vector<size_t>& targets = it->second;
        if (targets.size() > kMaxInhibitionFanout) {
          auto [e, added] = every.emplace(t, every.size());
          if (added) {
            os_ << "  t" << e->second << " [shape=hexagon, style=dashed, label="
                << q("every " + t + "\n(" + std::to_string(targets.size()) + " instances)")
                << ", tooltip=" << q("all instances of " + t) << "];\n";
          }
          edge(k, "t" + std::to_string(e->second), inst.id + " inhibits every " + t);
          continue;
        }
        for (size_t target : targets) {
          if (target == k) continue;
          edge(k, "i" + std::to_string(target),
               inst.id + " inhibits " + plan_.instances[target].id + " (" + t + ")");
        }
      }
      for (const auto& id : inst.incompatible_instances) {
        auto target = find(id);
        if (!target || *target == k) continue;
        edge(k, "i" + std::to_string(*target), inst.id + " inhibits " + id);
      }
    }
  }

  void rule(size_t k) {
    const PlanRule& r = plan_.rules[k];
    std::vector<size_t> sources, targets;
    for (const auto& s : r.sources) {
      if (auto i = find(s)) sources.push_back(*i);
    }
    for (const auto& t : r.targets) {
      if (auto i = find(t)) targets.push_back(*i);
    }
    if (sources.empty() || targets.empty()) {
      os_ << "  // rule " << k << " names no instance of the plan on one side: not drawn\n";
      return;
    }
    std::string label = std::string(eventWord(r.event)) + "→" + actionWord(r.action);
    if (r.delay != 0) label += " +" + formatNumber(r.delay) + "s";
    if (r.action == sstar::RuleAction::Violation) {
      if (r.guard == sstar::RuleGuard::NotEnded) label += " if not ended";
      if (r.guard == sstar::RuleGuard::NotStarted) label += " if not started";
    }
    std::string tooltip = r.description.empty() ? label : r.description;
    if (!r.unless_activated.empty()) tooltip += "; unless activated: " + idsOf(r.unless_activated);
    const char* colour = actionColour(r.action);
    const std::string style =
        std::string("style=dotted, penwidth=1.5, color=") + colour + ", fontcolor=" + colour;
    if (sources.size() == 1 && targets.size() == 1) {
      os_ << "  s" << sources[0] << " -> i" << targets[0] << " [" << style << ", label=" << q(label)
          << ", tooltip=" << q(tooltip) << "];\n";
      return;
    }
    // A join or a fan-out: through one point that carries the label.
    os_ << "  j" << k << " [shape=point, width=0.08, color=" << colour << ", xlabel=" << q(label)
        << ", fontsize=8, fontcolor=" << colour << ", tooltip=" << q(tooltip) << "];\n";
    for (size_t s : sources) {
      os_ << "  s" << s << " -> j" << k << " [" << style
          << ", arrowhead=none, tooltip=" << q(tooltip) << "];\n";
    }
    for (size_t t : targets) {
      os_ << "  j" << k << " -> i" << t << " [" << style << ", tooltip=" << q(tooltip) << "];\n";
    }
  }

  std::ostream& os_;
  const NetworkPlan& plan_;
  const Catalog& catalog_;
  std::unordered_map<std::string, size_t> index_;
  std::map<std::string, std::vector<size_t>> by_type_;
  std::vector<bool> status_read_;
  std::vector<Rep> reps_;
  std::unordered_map<std::string, size_t> rep_index_;
  std::vector<Data> data_;
  std::map<std::tuple<size_t, size_t, bool>, size_t> data_index_;
};

}  // namespace

void writeNetworkDot(std::ostream& os, const NetworkPlan& plan, const Catalog& catalog) {
  NetDotWriter(os, plan, catalog).write();
}

}  // namespace sstar::mission
