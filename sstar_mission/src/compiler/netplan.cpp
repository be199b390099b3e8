// The network builder (thesis 5.2-5.3): intermediate graph -> NetworkPlan ->
// sstar_core network. The mapping of each relation is in netplan.h.
#include "sstar_mission/netplan.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

#include "sstar_core/completion.h"
#include "sstar_core/registry.h"
#include "sstar_mission/units.h"

namespace sstar::mission {

const char* roleName(PlanInstance::Role r) {
  switch (r) {
    case PlanInstance::Role::Mission:
      return "mission";
    case PlanInstance::Role::Pseudo:
      return "pseudo";
    case PlanInstance::Role::WhileEnsure:
      return "while_ensure";
    case PlanInstance::Role::Cancel:
      return "cancel";
    case PlanInstance::Role::Supporting:
      return "supporting";
    case PlanInstance::Role::Default:
      return "default";
  }
  return "?";
}

const PlanInstance* NetworkPlan::find(const std::string& id) const {
  for (const auto& i : instances) {
    if (i.id == id) return &i;
  }
  return nullptr;
}

long NetworkPlan::indexOf(const std::string& id) const {
  for (size_t k = 0; k < instances.size(); ++k) {
    if (instances[k].id == id) return static_cast<long>(k);
  }
  return -1;
}

namespace {

using ir::Node;
using ir::NodeId;
using ir::NodeKind;
using ir::Relation;

bool isGroup(const Node& n) { return n.kind == NodeKind::Phase || n.kind == NodeKind::While; }

constexpr uint32_t kNone = 0xffffffffu;

using Ids = IndexList;  // instance indices

/// The parts joined, in one allocation (a plan has a description per rule).
template <class... Parts>
std::string cat(const Parts&... parts) {
  const std::string_view views[] = {std::string_view(parts)...};
  size_t size = 0;
  for (std::string_view v : views) size += v.size();
  std::string out;
  out.reserve(size);
  for (std::string_view v : views) out += v;
  return out;
}

/// `a` followed by the members of `b` that are not in it.
Ids merged(Ids a, const Ids& b) {
  for (uint32_t x : b) {
    if (std::find(a.begin(), a.end(), x) == a.end()) a.push_back(x);
  }
  return a;
}

class Planner {
 public:
  Planner(const ir::Graph& g, const Catalog& catalog, const PlanOptions& options)
      : g_(g), catalog_(catalog), options_(options) {}

  NetworkPlan run() {
    const size_t n = g_.nodes().size();
    instance_of_.assign(n, kNone);
    cancel_of_.assign(n, kNone);
    stoppable_.assign(n, 0);
    seen_.assign(n, 0);
    cancels_inside_.reserve(n / 4 + 16);
    findStoppableGroups();
    instances();
    rules();
    supportingAndDefault();
    plan_.representations.assign(reps_.begin(), reps_.end());
    if (options_.optimise) plan_.removed_pseudo = removePseudoBehaviours(plan_);
    return std::move(plan_);
  }

 private:
  const Node& node(NodeId n) const { return g_.node(n); }

  // --- instances --------------------------------------------------------------
  void findStoppableGroups() {
    for (const auto& e : g_.edges()) {
      NodeId target = ir::kNoNode;
      switch (e.relation) {
        case Relation::Within:
          if (node(e.to).termination == sstar::Termination::Continuous) target = e.to;
          break;
        case Relation::EndsWith:
        case Relation::EndsDuring:
          target = e.from;
          break;
        default:
          break;
      }
      if (target != ir::kNoNode && isGroup(node(target))) stoppable_[target] = 1;
    }
  }

  // A manifest's default number is in its parameter's unit (as a bare
  // number in the mission is); the runtime binds a default as it is, so a
  // default that is not already in SI is bound here, converted, for each
  // argument the mission leaves out.
  void bindConvertedDefaults(std::string_view behaviour,
                             std::vector<std::optional<PlanBinding>>& arguments) {
    auto it = converted_defaults_.find(behaviour);
    if (it == converted_defaults_.end()) {
      std::vector<std::pair<size_t, double>> list;
      if (const sstar::BehaviourManifest* m = catalog_.findBehaviour(std::string(behaviour))) {
        for (size_t k = 0; k < m->params.size(); ++k) {
          const sstar::ParamSpec& p = m->params[k];
          const int slot = m->inputIndex(p.slot);
          if (!p.default_number || slot < 0 || !m->inputs[slot].default_rep.empty()) continue;
          const double si = toSI(*p.default_number, p.unit);
          if (si != *p.default_number) list.emplace_back(k, si);
        }
      }
      it = converted_defaults_.emplace(behaviour, std::move(list)).first;
    }
    for (const auto& [k, si] : it->second) {
      if (arguments.size() <= k) arguments.resize(k + 1);
      if (!arguments[k]) arguments[k] = PlanBinding{"", "", si};
    }
  }

  uint32_t add(PlanInstance i) {
    const auto k = static_cast<uint32_t>(plan_.instances.size());
    plan_.instances.push_back(std::move(i));
    return k;
  }

  void instances() {
    // About one instance per node; exact would need a pass of its own.
    plan_.instances.reserve(g_.nodes().size() + 16);
    for (const Node& n : g_.nodes()) {
      if (n.kind == NodeKind::Phase) {
        if (stoppable_[n.index]) addCancel(n);
        continue;
      }
      // Made in place: an instance is a few hundred bytes.
      instance_of_[n.index] = static_cast<uint32_t>(plan_.instances.size());
      PlanInstance& i = plan_.instances.emplace_back();
      i.id = n.id;
      i.node = n.index;
      switch (n.kind) {
        case NodeKind::Start:
        case NodeKind::End:
          i.behaviour = n.kind == NodeKind::Start ? sstar::kStartBehaviour : sstar::kEndBehaviour;
          i.role = PlanInstance::Role::Pseudo;
          break;
        case NodeKind::Behaviour:
          i.behaviour = n.name;
          i.role = PlanInstance::Role::Mission;
          i.reactive = false;  // activated by its rules, not armed (5.4)
          i.arguments.reserve(n.arguments.size());
          for (const auto& a : n.arguments) {
            switch (a.kind) {
              case ir::Argument::Kind::Default:
                i.arguments.emplace_back(std::nullopt);
                break;
              case ir::Argument::Kind::Number:
                i.arguments.push_back(PlanBinding{"", "", a.value});
                break;
              case ir::Argument::Kind::Representation:
              case ir::Argument::Kind::Field:
                i.arguments.push_back(PlanBinding{std::string(a.representation),
                                                  std::string(a.field), std::nullopt});
                // The representations the plan binds by name (runs of one are common).
                if (last_rep_.data() == nullptr || last_rep_ != a.representation) {
                  reps_.emplace(a.representation);
                  last_rep_ = a.representation;
                }
                break;
            }
          }
          bindConvertedDefaults(n.name, i.arguments);
          if (seen_types_.insert(n.name).second) mission_types_.emplace(n.name);
          break;
        case NodeKind::While: {
          i.behaviour = sstar::kWhileEnsureBehaviour;
          i.role = PlanInstance::Role::WhileEnsure;
          const ir::EnsureClause& clause = n.ensureClause();
          i.period = clause.period;
          if (clause.predicate) {
            // Shares the graph's clause, which every copy of the block has.
            auto owner = n.ensure_clause;
            i.predicate = std::shared_ptr<const ir::Expr>(owner, &*owner->predicate);
          }
          // Exception records name their block by this label: the block's
          // instance id, which tells inlined copies apart (3.1.5 has two W1s).
          i.label = n.id;
          for (const auto& p : clause.prohibited) {
            if (std::find(i.incompatible_types.begin(), i.incompatible_types.end(), p.behaviour) ==
                i.incompatible_types.end())
              i.incompatible_types.push_back(p.behaviour);
          }
          for (NodeId p = n.parent; p != ir::kNoNode; p = node(p).parent) {
            if (node(p).kind == NodeKind::While) i.incompatible_instances.emplace_back(node(p).id);
          }
          if (stoppable_[n.index]) addCancel(n);  // after the while-ensure, as it always was
          break;
        }
        case NodeKind::Phase:
          break;
      }
    }
  }

  void addCancel(const Node& n) {
    PlanInstance c;
    c.id = cat(n.id, "/cancel");
    c.behaviour = sstar::kEndBehaviour;
    c.role = PlanInstance::Role::Cancel;
    c.node = n.index;
    cancel_of_[n.index] = add(std::move(c));
  }

  // --- how nodes appear in rules ---------------------------------------------
  /// Instances to activate for node n, with everything that starts with it.
  void activation(NodeId n, Ids& out) {
    if (seen_[n] == stamp_) return;
    seen_[n] = stamp_;
    const Node& x = node(n);
    switch (x.kind) {
      case NodeKind::Phase:
        activation(x.begin, out);  // with what starts with the Start
        break;
      case NodeKind::While:
        activation(x.begin, out);
        out.push_back(instance_of_[n]);  // the while-ensure behaviour
        break;
      default:
        out.push_back(instance_of_[n]);
        break;
    }
    for (uint32_t e : g_.out(n)) {
      const ir::Edge& edge = g_.edges()[e];
      if (edge.relation == Relation::StartsWith) activation(edge.to, out);
    }
  }
  Ids activation(NodeId n) {
    Ids out;
    // A new mark for "seen in this walk", instead of a set per walk.
    if (++stamp_ == 0) {
      std::fill(seen_.begin(), seen_.end(), 0);
      stamp_ = 1;
    }
    activation(n, out);
    return out;
  }
  uint32_t startedOf(NodeId n) const {
    const Node& x = node(n);
    return instance_of_[isGroup(x) ? x.begin : n];
  }
  uint32_t endedOf(NodeId n) const {
    const Node& x = node(n);
    return instance_of_[isGroup(x) ? x.finish : n];
  }
  /// Cancel markers of the stoppable groups around n (not n itself), inner
  /// first; the same for every node of a group, so made once per group.
  const Ids& cancels(NodeId n) {
    static const Ids kNoCancels;
    const NodeId p = node(n).parent;
    return p == ir::kNoNode ? kNoCancels : cancelsInside(p);
  }
  const Ids& cancelsInside(NodeId group) {
    auto it = cancels_inside_.find(group);
    if (it != cancels_inside_.end()) return it->second;
    Ids out;
    if (stoppable_[group]) out.push_back(cancel_of_[group]);
    const NodeId p = node(group).parent;
    if (p != ir::kNoNode) {
      const Ids& above = cancelsInside(p);
      out.insert(out.end(), above.begin(), above.end());
    }
    return cancels_inside_.emplace(group, std::move(out)).first->second;
  }

  void rule(Ids sources, sstar::RuleEvent event, sstar::RuleAction action, Ids targets, Ids unless,
            std::string description, double delay = 0,
            sstar::RuleGuard guard = sstar::RuleGuard::Always) {
    PlanRule& r = plan_.rules.emplace_back();
    r.sources = std::move(sources);
    r.event = event;
    r.action = action;
    r.targets = std::move(targets);
    r.unless_activated = std::move(unless);
    r.description = std::move(description);
    r.delay = delay;
    r.guard = guard;
  }

  /// Everything inside group n that can be running: behaviours and
  /// while-ensure behaviours, deep.
  void inside(NodeId n, Ids& out) const {
    for (NodeId m : node(n).members) {
      const Node& x = node(m);
      if (x.kind == NodeKind::Behaviour || x.kind == NodeKind::While)
        out.push_back(instance_of_[m]);
      if (isGroup(x)) inside(m, out);
    }
  }

  void stop(NodeId n, const Ids& sources, sstar::RuleEvent event, const Ids& unless,
            const std::string& why) {
    const Node& x = node(n);
    if (!isGroup(x)) {
      rule(sources, event, sstar::RuleAction::Stop, {instance_of_[n]}, unless, why);
      return;
    }
    // Disarm the group first (its cancel marker), then stop what runs in it,
    // then end it: its End is what the rules outside wait for.
    const uint32_t finish = instance_of_[x.finish];
    rule(sources, event, sstar::RuleAction::Activate, {cancel_of_[n]}, merged(unless, {finish}),
         cat(why, " (disarm ", x.id, ")"));
    Ids running;
    inside(n, running);
    if (!running.empty()) rule(sources, event, sstar::RuleAction::Stop, running, unless, why);
    rule(sources, event, sstar::RuleAction::Activate, {finish}, merged(unless, {finish}),
         cat(why, " (end ", x.id, ")"));
  }

  // --- rules -------------------------------------------------------------------
  void rules() {
    plan_.rules.reserve(g_.nodes().size() + g_.edges().size() / 2);
    followedBy();
    for (const auto& e : g_.edges()) {
      switch (e.relation) {
        case Relation::FollowedBy:
        case Relation::StartsWith:
          continue;
        default:
          break;
      }
      const Ids unless = merged(cancels(e.from), cancels(e.to));
      const std::string_view a = node(e.from).id;
      const std::string_view b = node(e.to).id;
      switch (e.relation) {
        case Relation::FollowedBy:
        case Relation::StartsWith:
          break;
        case Relation::Within:
          rule({startedOf(e.to)}, sstar::RuleEvent::Started, sstar::RuleAction::Activate,
               activation(e.from), unless, cat(a, " within ", b));
          if (node(e.to).termination == sstar::Termination::Continuous)
            stop(e.to, {endedOf(e.from)}, sstar::RuleEvent::Ended, unless, cat(a, " within ", b));
          rule({endedOf(e.to)}, sstar::RuleEvent::Ended, sstar::RuleAction::Violation,
               {endedOf(e.from)}, unless, cat(a, " within ", b, ": ", b, " ended first"), 0,
               sstar::RuleGuard::NotEnded);
          break;
        case Relation::During:
          rule({startedOf(e.to)}, sstar::RuleEvent::Started, sstar::RuleAction::Activate,
               activation(e.from), unless, cat(a, " during ", b));
          break;
        case Relation::StartsAfter:
          rule({endedOf(e.to)}, sstar::RuleEvent::Ended, sstar::RuleAction::Activate,
               activation(e.from), unless, cat(a, " starts after ", b), e.delay);
          break;
        case Relation::EndsWith:
          if (e.list) break;  // joined per member below
          stop(e.from, {endedOf(e.to)}, sstar::RuleEvent::Ended, unless, cat(a, " ends with ", b));
          rule({endedOf(e.from)}, sstar::RuleEvent::Ended, sstar::RuleAction::Violation,
               {endedOf(e.to)}, unless, cat(a, " ends with ", b, ": ", a, " ended first"), 0,
               sstar::RuleGuard::NotEnded);
          break;
        case Relation::EndsDuring:
          stop(e.from, {endedOf(e.to)}, sstar::RuleEvent::Ended, unless,
               cat(a, " ends during ", b));
          rule({endedOf(e.from)}, sstar::RuleEvent::Ended, sstar::RuleAction::Violation,
               {startedOf(e.to)}, unless,
               cat(a, " ends during ", b, ": ", a, " ended before ", b, " started"), 0,
               sstar::RuleGuard::NotStarted);
          break;
      }
    }
    listEnds();
    whiles();
  }

  /// One join rule per target over all its FollowedBy predecessors; targets
  /// with the same predecessors share one rule (one dispatch instant).
  void followedBy() {
    // Targets are grouped by (the set of predecessors, the delay, the unless
    // list). Two targets in one group have the same first predecessor, so the
    // rules made so far are chained by theirs and a target is compared only
    // with the rules of its own first predecessor (an instance made just
    // before it, mostly: the lookup stays in cache, unlike a hash table of a
    // million keys).
    std::vector<uint32_t> head(plan_.instances.size(), kNone);  // by lowest source
    std::vector<uint32_t> next;                                 // by rule, the chain
    Ids sources, sorted, other;
    // The sources' ids for the description, from the graph (an instance's id
    // is its node's): the graph keeps them in node order, near the nodes
    // read here, while the plan's instances were made a pass ago and are out
    // of cache in a big plan.
    std::vector<std::string_view> source_ids;
    for (const Node& t : g_.nodes()) {
      sources.clear();
      source_ids.clear();
      double delay = 0;
      for (uint32_t ei : g_.in(t.index)) {
        const ir::Edge& e = g_.edges()[ei];
        if (e.relation != Relation::FollowedBy) continue;
        const Node& from = node(e.from);
        const NodeId ended = isGroup(from) ? from.finish : e.from;
        const uint32_t s = instance_of_[ended];
        if (std::find(sources.begin(), sources.end(), s) == sources.end()) {
          sources.push_back(s);
          source_ids.push_back(node(ended).id);
        }
        delay = std::max(delay, e.delay);
      }
      if (sources.empty()) continue;
      Ids unless = cancels(t.index);
      if (t.kind == NodeKind::End && t.parent != ir::kNoNode && stoppable_[t.parent]) {
        // A stopped group's End was activated by the stop: not again.
        unless = merged(std::move(unless), {instance_of_[t.index]});
      }
      sorted = sources;
      std::sort(sorted.begin(), sorted.end());
      const uint32_t lowest = sorted.front();
      uint32_t found = kNone;
      for (uint32_t k = head[lowest]; k != kNone; k = next[k - first_rule_]) {
        const PlanRule& r = plan_.rules[k];
        if (r.delay != delay || r.unless_activated != unless || r.sources.size() != sorted.size())
          continue;
        other = r.sources;
        std::sort(other.begin(), other.end());
        if (other == sorted) {
          found = k;
          break;
        }
      }
      if (found != kNone) {
        auto& r = plan_.rules[found];
        r.targets = merged(std::move(r.targets), activation(t.index));
        r.description += ", ";
        r.description += t.id;
        continue;
      }
      // "a, b ; t", in one allocation (a million rules have one each).
      size_t length = 3 + t.id.size();
      for (std::string_view s : source_ids) length += s.size() + 2;
      std::string description;
      description.reserve(length);
      for (std::string_view s : source_ids) {
        if (!description.empty()) description += ", ";
        description += s;
      }
      description += " ; ";
      description += t.id;
      const auto k = static_cast<uint32_t>(plan_.rules.size());
      if (next.empty()) first_rule_ = k;
      next.push_back(head[lowest]);
      head[lowest] = k;
      rule(sources, sstar::RuleEvent::Ended, sstar::RuleAction::Activate, activation(t.index),
           std::move(unless), std::move(description), delay);
    }
  }

  /// End-aligned lists: each continuous member is stopped once every
  /// terminating member has ended.
  void listEnds() {
    std::map<NodeId, std::vector<NodeId>> refs;
    for (const auto& e : g_.edges()) {
      if (e.relation == Relation::EndsWith && e.list) refs[e.from].push_back(e.to);
    }
    for (const auto& [c, ts] : refs) {
      Ids sources;
      Ids unless = cancels(c);
      for (NodeId t : ts) {
        sources.push_back(endedOf(t));
        unless = merged(std::move(unless), cancels(t));
      }
      stop(c, sources, sstar::RuleEvent::Ended, unless,
           cat("(... ", node(c).id, "]: the list's terminating members ended"));
    }
  }

  /// A while-ensure behaviour ends with its block.
  void whiles() {
    for (const Node& w : g_.nodes()) {
      if (w.kind != NodeKind::While) continue;
      rule({instance_of_[w.finish]}, sstar::RuleEvent::Ended, sstar::RuleAction::Stop,
           {instance_of_[w.index]}, cancels(w.index), cat("while ", w.id, " ended"));
    }
  }

  // --- 5.3 -----------------------------------------------------------------------
  void supportingAndDefault() {
    std::set<std::string> present(options_.present.begin(), options_.present.end());
    std::string def = options_.default_behaviour.empty() ? catalog_.default_behaviour
                                                         : options_.default_behaviour;
    if (def == "-") def.clear();
    if (options_.supporting) {
      std::vector<std::string> sa = options_.sensors_and_actuators;
      if (sa.empty()) {
        for (const auto& r : catalog_.representations()) {
          if (r.role != RepresentationRole::Internal) sa.push_back(r.name);
        }
      }
      std::vector<const sstar::BehaviourManifest*> manifests;
      for (const auto& m : catalog_.behaviours()) manifests.push_back(&m);
      std::vector<std::string> types(mission_types_.begin(), mission_types_.end());
      sstar::CompleteNetwork c = sstar::completeNetwork(manifests, sa, types);
      for (const auto& type : c.supporting) {
        if (present.count(type) || type == def) continue;
        PlanInstance i;
        i.id = type;
        i.behaviour = type;
        i.role = PlanInstance::Role::Supporting;
        add(std::move(i));
      }
    }
    if (!def.empty() && !present.count(def) && catalog_.findBehaviour(def) != nullptr) {
      PlanInstance i;
      i.id = catalog_.findBehaviour(def)->name;
      i.behaviour = i.id;
      i.role = PlanInstance::Role::Default;
      i.reactive = false;  // runs when no mission does: stopped and resumed by the mission
      const uint32_t k = add(std::move(i));
      rule({instance_of_[g_.start]}, sstar::RuleEvent::Started, sstar::RuleAction::Stop, {k}, {},
           "the mission starts: the default behaviour stops");
      rule({instance_of_[g_.end]}, sstar::RuleEvent::Ended, sstar::RuleAction::Activate, {k}, {},
           "the mission ended: the default behaviour resumes");
    }
    plan_.mission_start = node(g_.start).id;
    plan_.mission_end = node(g_.end).id;
  }

  const ir::Graph& g_;
  const Catalog& catalog_;
  const PlanOptions& options_;
  NetworkPlan plan_;
  std::vector<uint32_t> instance_of_;  ///< by node: its instance (kNone for a Phase)
  std::vector<uint32_t> cancel_of_;    ///< by node: its cancel marker, if stoppable
  std::vector<uint8_t> stoppable_;     ///< by node
  std::vector<uint32_t> seen_;         ///< by node: the stamp of the walk that saw it
  uint32_t stamp_ = 0;
  uint32_t first_rule_ = 0;  ///< the first rule followedBy() made
  std::unordered_map<NodeId, Ids> cancels_inside_;
  std::set<std::string> mission_types_;
  std::unordered_set<std::string_view> seen_types_;  ///< views of node names: the quick test
  /// Per behaviour type: the parameters whose default must be bound converted.
  std::unordered_map<std::string_view, std::vector<std::pair<size_t, double>>> converted_defaults_;
  std::set<std::string> reps_;
  std::string_view last_rep_;  ///< the last representation inserted in reps_
};

}  // namespace

NetworkPlan planNetwork(const ir::Graph& graph, const Catalog& catalog,
                        const PlanOptions& options) {
  if (graph.start == ir::kNoNode || graph.end == ir::kNoNode) return NetworkPlan{};
  return Planner(graph, catalog, options).run();
}

// --- 5.2.2: removing the pseudo-behaviours ---------------------------------------

size_t removePseudoBehaviours(NetworkPlan& plan) {
  auto& rules = plan.rules;
  const size_t n = plan.instances.size();
  std::vector<bool> dead(rules.size(), false);
  // By instance: the rules that activate it, the rules it is a source of,
  // and whether a guard, stop or unless list names it (then it stays).
  std::vector<std::vector<size_t>> producers(n), consumers(n);
  std::vector<uint8_t> pinned(n, 0);
  auto valid = [n](uint32_t k) { return k < n; };
  for (size_t k = 0; k < rules.size(); ++k) {
    const PlanRule& r = rules[k];
    for (uint32_t s : r.sources) {
      if (valid(s)) consumers[s].push_back(k);
    }
    for (uint32_t t : r.targets) {
      if (!valid(t)) continue;
      if (r.action == sstar::RuleAction::Activate) {
        producers[t].push_back(k);
      } else {
        pinned[t] = 1;
      }
    }
    for (uint32_t u : r.unless_activated) {
      if (valid(u)) pinned[u] = 1;
    }
  }
  auto live = [&](std::vector<size_t>& v) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](size_t k) { return dead[k]; }), v.end());
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  std::vector<uint8_t> removed(n, 0);
  size_t removed_count = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (uint32_t i = 0; i < n; ++i) {
      const PlanInstance& inst = plan.instances[i];
      if (inst.role != PlanInstance::Role::Pseudo || removed[i]) continue;
      // The mission's Start and End (by id: a hand-built plan may repeat it).
      if (inst.id == plan.mission_start || inst.id == plan.mission_end) continue;
      if (pinned[i]) continue;
      auto& prod = producers[i];
      auto& cons = consumers[i];
      live(prod);
      live(cons);
      if (prod.size() != 1) continue;
      const PlanRule a = rules[prod.front()];
      if (std::find(a.sources.begin(), a.sources.end(), i) != a.sources.end()) continue;
      // Every consumer must be expressible without the relay.
      bool ok = true;
      for (size_t c : cons) {
        const PlanRule& r = rules[c];
        bool sole = r.sources.size() == 1;
        if (sole) {
          if (a.delay > 0 && r.action != sstar::RuleAction::Activate) ok = false;
          // The delays add up; past what a rule may wait, the relay stays.
          if (!(r.delay + a.delay <= sstar::kMaxDelaySeconds)) ok = false;
        } else if (!(a.event == sstar::RuleEvent::Ended && r.event == sstar::RuleEvent::Ended &&
                     a.delay == 0 && a.unless_activated.empty())) {
          ok = false;
        }
        if (r.event == sstar::RuleEvent::Failed) ok = false;  // a pseudo never fails
      }
      if (!ok) continue;
      for (size_t c : cons) {
        PlanRule& r = rules[c];
        if (r.sources.size() == 1) {
          r.sources = a.sources;
          r.event = a.event;
          r.delay += a.delay;
          for (uint32_t u : a.unless_activated) {
            if (std::find(r.unless_activated.begin(), r.unless_activated.end(), u) ==
                r.unless_activated.end())
              r.unless_activated.push_back(u);
          }
        } else {
          std::vector<uint32_t> sources;
          for (uint32_t s : r.sources) {
            if (s != i) sources.push_back(s);
          }
          for (uint32_t s : a.sources) {
            if (std::find(sources.begin(), sources.end(), s) == sources.end())
              sources.push_back(s);
          }
          r.sources = std::move(sources);
        }
        for (uint32_t s : r.sources) {
          if (valid(s)) consumers[s].push_back(c);
        }
      }
      PlanRule& ar = rules[prod.front()];
      ar.targets.erase(std::remove(ar.targets.begin(), ar.targets.end(), i), ar.targets.end());
      if (ar.targets.empty()) dead[prod.front()] = true;
      cons.clear();
      prod.clear();
      removed[i] = 1;
      ++removed_count;
      changed = true;
    }
  }
  std::vector<PlanRule> kept;
  kept.reserve(rules.size());
  for (size_t k = 0; k < rules.size(); ++k) {
    if (!dead[k]) kept.push_back(std::move(rules[k]));
  }
  rules = std::move(kept);
  if (removed_count == 0) return 0;
  // The instances left move down: renumber what the rules name.
  std::vector<uint32_t> renumber(n, 0xffffffffu);
  std::vector<PlanInstance> instances;
  instances.reserve(n - removed_count);
  for (uint32_t i = 0; i < n; ++i) {
    if (removed[i]) continue;
    renumber[i] = static_cast<uint32_t>(instances.size());
    instances.push_back(std::move(plan.instances[i]));
  }
  plan.instances = std::move(instances);
  for (PlanRule& r : rules) {
    for (auto* list : {&r.sources, &r.targets, &r.unless_activated}) {
      for (uint32_t& k : *list) {
        if (valid(k)) k = renumber[k];
      }
    }
  }
  return removed_count;
}

// --- instantiation -------------------------------------------------------------

sstar::BehaviourInstance* Instantiated::find(const std::string& id) const {
  for (auto* i : instances) {
    if (i->id() == id) return i;
  }
  return nullptr;
}

sstar::PredicatePtr toPredicate(const ir::Expr& e, sstar::Network& net, const std::string& who) {
  using P = sstar::Predicate;
  auto child = [&](size_t k) { return toPredicate(e.children.at(k), net, who); };
  switch (e.op) {
    case ir::Expr::Op::And:
      return P::both(child(0), child(1));
    case ir::Expr::Op::Or:
      return P::either(child(0), child(1));
    case ir::Expr::Op::Not:
      return P::negate(child(0));
    case ir::Expr::Op::Eq:
      return P::compare(P::Op::Eq, child(0), child(1));
    case ir::Expr::Op::Ne:
      return P::compare(P::Op::Ne, child(0), child(1));
    case ir::Expr::Op::Lt:
      return P::compare(P::Op::Lt, child(0), child(1));
    case ir::Expr::Op::Le:
      return P::compare(P::Op::Le, child(0), child(1));
    case ir::Expr::Op::Gt:
      return P::compare(P::Op::Gt, child(0), child(1));
    case ir::Expr::Op::Ge:
      return P::compare(P::Op::Ge, child(0), child(1));
    case ir::Expr::Op::Number:
      return P::literal(sstar::Value(e.number), e.text);
    case ir::Expr::Op::Field: {
      auto rep = net.representation(e.representation);
      if (!rep) {
        throw sstar::ConfigError("while '" + who + "': the predicate reads representation '" +
                                 e.representation + "', which is not in the network");
      }
      return P::field(rep, e.field, e.text);
    }
  }
  throw sstar::ConfigError("while '" + who + "': malformed predicate");
}

namespace {

/// instantiate() for a plan it may only read (kConsume false) or one it
/// consumes (true): then each instance's strings and lists are moved into
/// the network instead of copied (an allocation or more per instance).
template <bool kConsume, class Plan>
Instantiated build(Plan& plan, sstar::Network& net, sstar::GroupId group) {
  static_assert(kConsume != std::is_const_v<Plan>, "only a plan it consumes is modified");
  auto give = [](auto& v) -> decltype(auto) {
    if constexpr (kConsume) {
      return std::move(v);
    } else {
      return static_cast<const std::remove_reference_t<decltype(v)>&>(v);
    }
  };
  Instantiated out;
  out.instances.reserve(plan.instances.size());
  net.reserve(plan.instances.size(), plan.rules.size(), group);
  // The mission's Start and End, by id (the network makes sure ids are
  // unique); they are the first instances of a planned mission. Found
  // before the ids are given away.
  size_t start = plan.instances.size(), end = plan.instances.size();
  for (size_t k = 0; k < plan.instances.size(); ++k) {
    const std::string& id = plan.instances[k].id;
    if (start == plan.instances.size() && id == plan.mission_start) start = k;
    if (end == plan.instances.size() && id == plan.mission_end) end = k;
    if (start < plan.instances.size() && end < plan.instances.size()) break;
  }
  // The representations arguments bind: a mission names a few, many times.
  std::unordered_map<std::string_view, std::shared_ptr<sstar::Representation>> reps;
  // A few instances ahead, the network is told which ids come (it then
  // fetches their slots in its id table while it adds the ones before).
  constexpr size_t kAhead = 4;
  for (size_t k = 0; k < std::min(kAhead, plan.instances.size()); ++k) {
    net.expectInstance(plan.instances[k].id);
  }
  for (size_t at = 0; at < plan.instances.size(); ++at) {
    auto& pi = plan.instances[at];
    if (at + kAhead < plan.instances.size()) net.expectInstance(plan.instances[at + kAhead].id);
    sstar::InstanceConfig cfg;
    cfg.group = group;
    cfg.reactive = pi.reactive;
    cfg.start_mode = pi.start_mode;
    if (pi.period) cfg.period = sstar::seconds(*pi.period);
    // Only the lists that hold something: a missing list is all defaults
    // (InstanceConfig), and most instances have only numbers or only
    // bindings, so this saves a vector per instance.
    bool bindings = false, numbers = false;
    for (const auto& a : pi.arguments) {
      if (a && a->number) numbers = true;
      if (a && !a->number) bindings = true;
    }
    if (bindings) cfg.arguments.reserve(pi.arguments.size());
    if (numbers) cfg.numbers.reserve(pi.arguments.size());
    for (size_t k = 0; k < pi.arguments.size(); ++k) {
      auto& a = pi.arguments[k];
      if (!a || a->number) {
        if (bindings) cfg.arguments.emplace_back(std::nullopt);
        if (numbers) cfg.numbers.emplace_back(a ? a->number : std::nullopt);
        continue;
      }
      auto known = reps.find(a->representation);
      if (known == reps.end()) {
        auto rep = net.representation(a->representation);
        if (!rep) {
          throw sstar::ConfigError("instance '" + pi.id + "': representation '" +
                                   a->representation + "' is not in the network");
        }
        known = reps.emplace(a->representation, std::move(rep)).first;  // kept in the plan
      }
      cfg.arguments.emplace_back(sstar::Binding{known->second, give(a->field)});
      if (numbers) cfg.numbers.emplace_back(std::nullopt);
    }
    if (pi.predicate) cfg.predicate = toPredicate(*pi.predicate, net, pi.id);
    // Last, as the messages above name the instance.
    cfg.id = give(pi.id);
    cfg.label = give(pi.label);
    cfg.incompatible_types = give(pi.incompatible_types);
    cfg.incompatible_instances = give(pi.incompatible_instances);
    sstar::BehaviourInstance& inst = net.addInstance(pi.behaviour, std::move(cfg));
    out.instances.push_back(&inst);
  }
  auto lookup = [&](uint32_t k, const PlanRule& r) {
    if (k >= out.instances.size())
      throw sstar::ConfigError("rule '" + r.description + "' names instance " + std::to_string(k) +
                               ", which the plan does not create");
    return out.instances[k];
  };
  // One rule, refilled for each: the network copies what it keeps, so the
  // vectors and the description keep their capacity from rule to rule
  // instead of being allocated for each of a million rules.
  sstar::TemporalRule t;
  // As for the ids above: a few rules ahead, the network is told which
  // instances come (in a big network they were made long before).
  constexpr size_t kRulesAhead = 8;
  std::vector<sstar::BehaviourInstance*> ahead;
  auto expect = [&](const PlanRule& r) {
    ahead.clear();
    for (uint32_t k : r.sources) {
      if (k < out.instances.size()) ahead.push_back(out.instances[k]);
    }
    const size_t n_sources = ahead.size();
    for (uint32_t k : r.targets) {
      if (k < out.instances.size()) ahead.push_back(out.instances[k]);
    }
    for (uint32_t k : r.unless_activated) {
      if (k < out.instances.size()) ahead.push_back(out.instances[k]);
    }
    net.expectRule(ahead.data(), n_sources, ahead.data() + n_sources, ahead.size() - n_sources);
  };
  for (size_t k = 0; k < std::min(kRulesAhead, plan.rules.size()); ++k) expect(plan.rules[k]);
  for (size_t at = 0; at < plan.rules.size(); ++at) {
    const PlanRule& r = plan.rules[at];
    if (at + kRulesAhead < plan.rules.size()) expect(plan.rules[at + kRulesAhead]);
    t.sources.clear();
    t.targets.clear();
    t.unless_activated.clear();
    for (uint32_t k : r.sources) t.sources.push_back(lookup(k, r));
    for (uint32_t k : r.targets) t.targets.push_back(lookup(k, r));
    for (uint32_t k : r.unless_activated) t.unless_activated.push_back(lookup(k, r));
    t.event = r.event;
    t.action = r.action;
    t.delay = sstar::seconds(r.delay);
    t.guard = r.guard;
    t.description.assign(r.description);
    net.addRule(t);
  }
  if (start < out.instances.size()) out.start = out.instances[start];
  if (end < out.instances.size()) out.end = out.instances[end];
  return out;
}

}  // namespace

Instantiated instantiate(const NetworkPlan& plan, sstar::Network& net, sstar::GroupId group) {
  return build<false>(plan, net, group);
}

Instantiated instantiate(NetworkPlan&& plan, sstar::Network& net, sstar::GroupId group) {
  return build<true>(plan, net, group);
}

}  // namespace sstar::mission
