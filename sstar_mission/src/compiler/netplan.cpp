// The network builder (thesis 5.2-5.3): intermediate graph -> NetworkPlan ->
// sstar_core network. The mapping of each relation is in netplan.h.
#include "sstar_mission/netplan.h"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "sstar_core/completion.h"
#include "sstar_core/registry.h"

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

namespace {

using ir::Node;
using ir::NodeId;
using ir::NodeKind;
using ir::Relation;

bool isGroup(const Node& n) { return n.kind == NodeKind::Phase || n.kind == NodeKind::While; }

class Planner {
 public:
  Planner(const ir::Graph& g, const Catalog& catalog, const PlanOptions& options)
      : g_(g), catalog_(catalog), options_(options) {}

  NetworkPlan run() {
    findStoppableGroups();
    instances();
    rules();
    supportingAndDefault();
    std::set<std::string> reps;
    for (const auto& i : plan_.instances) {
      for (const auto& a : i.arguments) {
        if (a && !a->number) reps.insert(a->representation);
      }
    }
    plan_.representations.assign(reps.begin(), reps.end());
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
      if (target != ir::kNoNode && isGroup(node(target))) stoppable_.insert(target);
    }
  }

  void add(PlanInstance i) {
    index_[i.id] = plan_.instances.size();
    plan_.instances.push_back(std::move(i));
  }

  void instances() {
    for (const Node& n : g_.nodes()) {
      PlanInstance i;
      i.id = n.id;
      i.node = n.index;
      switch (n.kind) {
        case NodeKind::Start:
        case NodeKind::End:
          i.behaviour = n.kind == NodeKind::Start ? sstar::kStartBehaviour : sstar::kEndBehaviour;
          i.role = PlanInstance::Role::Pseudo;
          add(std::move(i));
          break;
        case NodeKind::Behaviour:
          i.behaviour = n.name;
          i.role = PlanInstance::Role::Mission;
          i.reactive = false;  // activated by its rules, not armed (5.4)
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
                i.arguments.push_back(PlanBinding{a.representation, a.field, std::nullopt});
                break;
            }
          }
          if (n.ensure) mission_types_.insert(n.name);
          mission_types_.insert(n.name);
          add(std::move(i));
          break;
        case NodeKind::While: {
          i.behaviour = sstar::kWhileEnsureBehaviour;
          i.role = PlanInstance::Role::WhileEnsure;
          i.period = n.period;
          i.predicate = n.predicate;
          // Exception records name their block by this label: the block's
          // instance id, which tells inlined copies apart (3.1.5 has two W1s).
          i.label = n.id;
          for (const auto& p : n.prohibited) {
            if (std::find(i.incompatible_types.begin(), i.incompatible_types.end(), p.behaviour) ==
                i.incompatible_types.end())
              i.incompatible_types.push_back(p.behaviour);
          }
          for (NodeId p = n.parent; p != ir::kNoNode; p = node(p).parent) {
            if (node(p).kind == NodeKind::While) i.incompatible_instances.push_back(node(p).id);
          }
          add(std::move(i));
          if (stoppable_.count(n.index)) addCancel(n);
          break;
        }
        case NodeKind::Phase:
          if (stoppable_.count(n.index)) addCancel(n);
          break;
      }
    }
  }

  void addCancel(const Node& n) {
    PlanInstance c;
    c.id = n.id + "/cancel";
    c.behaviour = sstar::kEndBehaviour;
    c.role = PlanInstance::Role::Cancel;
    c.node = n.index;
    add(std::move(c));
  }

  // --- how nodes appear in rules ---------------------------------------------
  /// Instances to activate for node n, with everything that starts with it.
  void activation(NodeId n, std::vector<std::string>& out, std::unordered_set<NodeId>& seen) {
    if (!seen.insert(n).second) return;
    const Node& x = node(n);
    switch (x.kind) {
      case NodeKind::Phase:
        activation(x.begin, out, seen);  // with what starts with the Start
        break;
      case NodeKind::While:
        activation(x.begin, out, seen);
        out.push_back(x.id);  // the while-ensure behaviour
        break;
      default:
        out.push_back(x.id);
        break;
    }
    for (uint32_t e : x.out) {
      const ir::Edge& edge = g_.edges()[e];
      if (edge.relation == Relation::StartsWith) activation(edge.to, out, seen);
    }
  }
  std::vector<std::string> activation(NodeId n) {
    std::vector<std::string> out;
    std::unordered_set<NodeId> seen;
    activation(n, out, seen);
    return out;
  }
  std::string startedOf(NodeId n) const {
    const Node& x = node(n);
    return isGroup(x) ? node(x.begin).id : x.id;
  }
  std::string endedOf(NodeId n) const {
    const Node& x = node(n);
    return isGroup(x) ? node(x.finish).id : x.id;
  }
  /// Cancel markers of the stoppable groups around n (not n itself).
  std::vector<std::string> cancels(NodeId n) const {
    std::vector<std::string> out;
    for (NodeId p = node(n).parent; p != ir::kNoNode; p = node(p).parent) {
      if (stoppable_.count(p)) out.push_back(node(p).id + "/cancel");
    }
    return out;
  }
  static std::vector<std::string> merged(std::vector<std::string> a,
                                         const std::vector<std::string>& b) {
    for (const auto& x : b) {
      if (std::find(a.begin(), a.end(), x) == a.end()) a.push_back(x);
    }
    return a;
  }

  void rule(std::vector<std::string> sources, sstar::RuleEvent event, sstar::RuleAction action,
            std::vector<std::string> targets, std::vector<std::string> unless,
            std::string description, double delay = 0,
            sstar::RuleGuard guard = sstar::RuleGuard::Always) {
    PlanRule r;
    r.sources = std::move(sources);
    r.event = event;
    r.action = action;
    r.targets = std::move(targets);
    r.unless_activated = std::move(unless);
    r.description = std::move(description);
    r.delay = delay;
    r.guard = guard;
    plan_.rules.push_back(std::move(r));
  }

  /// Everything inside group n that can be running: behaviours and
  /// while-ensure behaviours, deep.
  void inside(NodeId n, std::vector<std::string>& out) const {
    for (NodeId m : node(n).members) {
      const Node& x = node(m);
      if (x.kind == NodeKind::Behaviour || x.kind == NodeKind::While) out.push_back(x.id);
      if (isGroup(x)) inside(m, out);
    }
  }

  void stop(NodeId n, const std::vector<std::string>& sources, sstar::RuleEvent event,
            const std::vector<std::string>& unless, const std::string& why) {
    const Node& x = node(n);
    if (!isGroup(x)) {
      rule(sources, event, sstar::RuleAction::Stop, {x.id}, unless, why);
      return;
    }
    // Disarm the group first (its cancel marker), then stop what runs in it,
    // then end it: its End is what the rules outside wait for.
    std::string finish = node(x.finish).id;
    rule(sources, event, sstar::RuleAction::Activate, {x.id + "/cancel"},
         merged(unless, {finish}), why + " (disarm " + x.id + ")");
    std::vector<std::string> running;
    inside(n, running);
    if (!running.empty())
      rule(sources, event, sstar::RuleAction::Stop, running, unless, why);
    rule(sources, event, sstar::RuleAction::Activate, {finish}, merged(unless, {finish}),
         why + " (end " + x.id + ")");
  }

  // --- rules -------------------------------------------------------------------
  void rules() {
    followedBy();
    for (const auto& e : g_.edges()) {
      std::vector<std::string> unless = merged(cancels(e.from), cancels(e.to));
      const std::string a = node(e.from).id, b = node(e.to).id;
      switch (e.relation) {
        case Relation::FollowedBy:
        case Relation::StartsWith:
          break;
        case Relation::Within:
          rule({startedOf(e.to)}, sstar::RuleEvent::Started, sstar::RuleAction::Activate,
               activation(e.from), unless, a + " within " + b);
          if (node(e.to).termination == sstar::Termination::Continuous)
            stop(e.to, {endedOf(e.from)}, sstar::RuleEvent::Ended, unless, a + " within " + b);
          rule({endedOf(e.to)}, sstar::RuleEvent::Ended, sstar::RuleAction::Violation,
               {endedOf(e.from)}, unless, a + " within " + b + ": " + b + " ended first", 0,
               sstar::RuleGuard::NotEnded);
          break;
        case Relation::During:
          rule({startedOf(e.to)}, sstar::RuleEvent::Started, sstar::RuleAction::Activate,
               activation(e.from), unless, a + " during " + b);
          break;
        case Relation::StartsAfter:
          rule({endedOf(e.to)}, sstar::RuleEvent::Ended, sstar::RuleAction::Activate,
               activation(e.from), unless, a + " starts after " + b, e.delay);
          break;
        case Relation::EndsWith:
          if (e.list) break;  // joined per member below
          stop(e.from, {endedOf(e.to)}, sstar::RuleEvent::Ended, unless, a + " ends with " + b);
          rule({endedOf(e.from)}, sstar::RuleEvent::Ended, sstar::RuleAction::Violation,
               {endedOf(e.to)}, unless, a + " ends with " + b + ": " + a + " ended first", 0,
               sstar::RuleGuard::NotEnded);
          break;
        case Relation::EndsDuring:
          stop(e.from, {endedOf(e.to)}, sstar::RuleEvent::Ended, unless,
               a + " ends during " + b);
          rule({endedOf(e.from)}, sstar::RuleEvent::Ended, sstar::RuleAction::Violation,
               {startedOf(e.to)}, unless,
               a + " ends during " + b + ": " + a + " ended before " + b + " started", 0,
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
    struct Key {
      std::vector<std::string> sources;
      double delay;
      std::vector<std::string> unless;
      bool operator<(const Key& o) const {
        return std::tie(sources, delay, unless) < std::tie(o.sources, o.delay, o.unless);
      }
    };
    std::map<Key, size_t> by_key;
    for (const Node& t : g_.nodes()) {
      std::vector<std::string> sources;
      double delay = 0;
      for (uint32_t ei : t.in) {
        const ir::Edge& e = g_.edges()[ei];
        if (e.relation != Relation::FollowedBy) continue;
        std::string s = endedOf(e.from);
        if (std::find(sources.begin(), sources.end(), s) == sources.end()) sources.push_back(s);
        delay = std::max(delay, e.delay);
      }
      if (sources.empty()) continue;
      Key key{sources, delay, cancels(t.index)};
      std::sort(key.sources.begin(), key.sources.end());
      std::vector<std::string> targets = activation(t.index);
      if (t.kind == NodeKind::End && t.parent != ir::kNoNode && stoppable_.count(t.parent)) {
        // A stopped group's End was activated by the stop: not again.
        key.unless = merged(key.unless, {t.id});
      }
      auto it = by_key.find(key);
      if (it != by_key.end()) {
        auto& r = plan_.rules[it->second];
        r.targets = merged(r.targets, targets);
        r.description += ", " + t.id;
        continue;
      }
      std::string description;
      for (const auto& s : sources) description += (description.empty() ? "" : ", ") + s;
      description += " ; " + t.id;
      by_key[key] = plan_.rules.size();
      rule(sources, sstar::RuleEvent::Ended, sstar::RuleAction::Activate, targets, key.unless,
           description, delay);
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
      std::vector<std::string> sources;
      std::vector<std::string> unless = cancels(c);
      for (NodeId t : ts) {
        sources.push_back(endedOf(t));
        unless = merged(unless, cancels(t));
      }
      stop(c, sources, sstar::RuleEvent::Ended, unless,
           "(... " + node(c).id + "]: the list's terminating members ended");
    }
  }

  /// A while-ensure behaviour ends with its block.
  void whiles() {
    for (const Node& w : g_.nodes()) {
      if (w.kind != NodeKind::While) continue;
      rule({node(w.finish).id}, sstar::RuleEvent::Ended, sstar::RuleAction::Stop, {w.id},
           cancels(w.index), "while " + w.id + " ended");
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
      std::string id = i.id;
      add(std::move(i));
      rule({node(g_.start).id}, sstar::RuleEvent::Started, sstar::RuleAction::Stop, {id}, {},
           "the mission starts: the default behaviour stops");
      rule({node(g_.end).id}, sstar::RuleEvent::Ended, sstar::RuleAction::Activate, {id}, {},
           "the mission ended: the default behaviour resumes");
    }
    plan_.mission_start = node(g_.start).id;
    plan_.mission_end = node(g_.end).id;
  }

  const ir::Graph& g_;
  const Catalog& catalog_;
  const PlanOptions& options_;
  NetworkPlan plan_;
  std::unordered_map<std::string, size_t> index_;
  std::unordered_set<NodeId> stoppable_;
  std::set<std::string> mission_types_;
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
  std::vector<bool> dead(rules.size(), false);
  std::unordered_map<std::string, std::vector<size_t>> producers, consumers;
  std::unordered_set<std::string> pinned;  // named by a guard, stop or unless list
  for (size_t k = 0; k < rules.size(); ++k) {
    const PlanRule& r = rules[k];
    for (const auto& s : r.sources) consumers[s].push_back(k);
    for (const auto& t : r.targets) {
      if (r.action == sstar::RuleAction::Activate) {
        producers[t].push_back(k);
      } else {
        pinned.insert(t);
      }
    }
    for (const auto& u : r.unless_activated) pinned.insert(u);
  }
  auto live = [&](std::vector<size_t>& v) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](size_t k) { return dead[k]; }), v.end());
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  std::unordered_set<std::string> removed;
  bool changed = true;
  while (changed) {
    changed = false;
    for (const auto& inst : plan.instances) {
      if (inst.role != PlanInstance::Role::Pseudo || removed.count(inst.id)) continue;
      if (inst.id == plan.mission_start || inst.id == plan.mission_end) continue;
      if (pinned.count(inst.id)) continue;
      auto& prod = producers[inst.id];
      auto& cons = consumers[inst.id];
      live(prod);
      live(cons);
      if (prod.size() != 1) continue;
      const PlanRule a = rules[prod.front()];
      if (std::find(a.sources.begin(), a.sources.end(), inst.id) != a.sources.end()) continue;
      // Every consumer must be expressible without the relay.
      bool ok = true;
      for (size_t c : cons) {
        const PlanRule& r = rules[c];
        bool sole = r.sources.size() == 1;
        if (sole) {
          if (a.delay > 0 && r.action != sstar::RuleAction::Activate) ok = false;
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
          for (const auto& u : a.unless_activated) {
            if (std::find(r.unless_activated.begin(), r.unless_activated.end(), u) ==
                r.unless_activated.end())
              r.unless_activated.push_back(u);
          }
        } else {
          std::vector<std::string> sources;
          for (const auto& s : r.sources) {
            if (s != inst.id) sources.push_back(s);
          }
          for (const auto& s : a.sources) {
            if (std::find(sources.begin(), sources.end(), s) == sources.end())
              sources.push_back(s);
          }
          r.sources = std::move(sources);
        }
        for (const auto& s : r.sources) consumers[s].push_back(c);
      }
      PlanRule& ar = rules[prod.front()];
      ar.targets.erase(std::remove(ar.targets.begin(), ar.targets.end(), inst.id),
                       ar.targets.end());
      if (ar.targets.empty()) dead[prod.front()] = true;
      cons.clear();
      prod.clear();
      removed.insert(inst.id);
      changed = true;
    }
  }
  std::vector<PlanRule> kept;
  for (size_t k = 0; k < rules.size(); ++k) {
    if (!dead[k]) kept.push_back(std::move(rules[k]));
  }
  rules = std::move(kept);
  plan.instances.erase(std::remove_if(plan.instances.begin(), plan.instances.end(),
                                      [&](const PlanInstance& i) { return removed.count(i.id); }),
                       plan.instances.end());
  return removed.size();
}

// --- instantiation -------------------------------------------------------------

sstar::BehaviourInstance* Instantiated::find(const std::string& id) const {
  for (auto* i : instances) {
    if (i->id() == id) return i;
  }
  return nullptr;
}

namespace {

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

}  // namespace

Instantiated instantiate(const NetworkPlan& plan, sstar::Network& net) {
  Instantiated out;
  std::unordered_map<std::string, sstar::BehaviourInstance*> by_id;
  for (const auto& pi : plan.instances) {
    sstar::InstanceConfig cfg;
    cfg.id = pi.id;
    cfg.label = pi.label;
    cfg.reactive = pi.reactive;
    if (pi.period) cfg.period = sstar::seconds(*pi.period);
    cfg.incompatible_types = pi.incompatible_types;
    cfg.incompatible_instances = pi.incompatible_instances;
    for (size_t k = 0; k < pi.arguments.size(); ++k) {
      const auto& a = pi.arguments[k];
      if (!a) {
        cfg.arguments.emplace_back(std::nullopt);
        cfg.numbers.emplace_back(std::nullopt);
        continue;
      }
      if (a->number) {
        cfg.arguments.emplace_back(std::nullopt);
        cfg.numbers.emplace_back(*a->number);
        continue;
      }
      auto rep = net.representation(a->representation);
      if (!rep) {
        throw sstar::ConfigError("instance '" + pi.id + "': representation '" +
                                 a->representation + "' is not in the network");
      }
      cfg.arguments.emplace_back(sstar::Binding{rep, a->field});
      cfg.numbers.emplace_back(std::nullopt);
    }
    if (pi.predicate) cfg.predicate = toPredicate(*pi.predicate, net, pi.id);
    sstar::BehaviourInstance& inst = net.addInstance(pi.behaviour, cfg);
    by_id[pi.id] = &inst;
    out.instances.push_back(&inst);
  }
  auto lookup = [&](const std::string& id, const PlanRule& r) {
    auto it = by_id.find(id);
    if (it == by_id.end())
      throw sstar::ConfigError("rule '" + r.description + "' names '" + id +
                               "', which the plan does not create");
    return it->second;
  };
  for (const auto& r : plan.rules) {
    sstar::TemporalRule t;
    for (const auto& s : r.sources) t.sources.push_back(lookup(s, r));
    for (const auto& s : r.targets) t.targets.push_back(lookup(s, r));
    for (const auto& s : r.unless_activated) t.unless_activated.push_back(lookup(s, r));
    t.event = r.event;
    t.action = r.action;
    t.delay = sstar::seconds(r.delay);
    t.guard = r.guard;
    t.description = r.description;
    net.addRule(std::move(t));
  }
  out.start = by_id.count(plan.mission_start) ? by_id[plan.mission_start] : nullptr;
  out.end = by_id.count(plan.mission_end) ? by_id[plan.mission_end] : nullptr;
  return out;
}

}  // namespace sstar::mission
