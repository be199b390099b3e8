#include "sstar_mission/executive.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <unordered_set>

#include "sstar_core/completion.h"
#include "sstar_core/registry.h"
#include "sstar_mission/compile.h"
#include "sstar_mission/network_file.h"

namespace sstar::mission {

const char* missionStateName(MissionState s) {
  switch (s) {
    case MissionState::Idle:
      return "idle";
    case MissionState::Compiling:
      return "compiling";
    case MissionState::Rejected:
      return "rejected";
    case MissionState::Running:
      return "running";
    case MissionState::Succeeded:
      return "succeeded";
    case MissionState::Failed:
      return "failed";
    case MissionState::Aborted:
      return "aborted";
    case MissionState::Preempted:
      return "preempted";
  }
  return "?";
}

/// The running (or last) mission: its group in the network, its graph (for
/// the phases and whiles around what runs) and its instances.
struct Executive::Mission {
  MissionReport report;
  ir::Graph graph;
  GroupId group = 0;
  bool in_network = false;
  std::vector<BehaviourInstance*> behaviours;  ///< Role::Mission, in plan order
  std::vector<ir::NodeId> behaviour_nodes;     ///< their graph nodes
  BehaviourInstance* start = nullptr;
  BehaviourInstance* end = nullptr;
  /// Every instance id of the group: the stops that removing it makes are
  /// delivered after its instances are gone, and still are this mission's.
  std::unordered_set<std::string> ids;
  /// A network file's: when its work is done (null: never, by itself).
  PredicatePtr until;
  std::string until_error;  ///< the last evaluation error reported
};

namespace {

std::vector<DiagnosticLine> flatten(const SourceFile& source, const Diagnostics& diags) {
  std::vector<DiagnosticLine> out;
  auto add = [&](const Diagnostic& d) {
    DiagnosticLine l;
    l.severity = d.severity;
    l.file = source.name();
    l.message = d.message;
    if (!source.text().empty()) {  // an empty mission has no line to point at
      const LineCol lc = source.lineCol(d.span.begin);
      l.line = lc.line;
      l.column = lc.column;
      if (lc.line > 0 && lc.line <= source.lineCount()) l.source_line = source.line(lc.line);
    }
    out.push_back(std::move(l));
  };
  for (const auto& d : diags.all()) {
    add(d);
    for (const auto& n : d.notes) add(n);
  }
  return out;
}

}  // namespace

Executive::Executive(ExecutiveOptions options)
    : options_(std::move(options)),
      registry_(options_.registry != nullptr ? options_.registry : &BehaviourRegistry::global()) {
  robot::validateTargets(options_.targets);
  robot::validateLandmarks(options_.landmarks);
  if (options_.map.enabled) options_.map.validate();
  if (options_.registry == nullptr) {
    robot::registerRobotBehaviours(BehaviourRegistry::global());
    robot::registerTargetBehaviours(BehaviourRegistry::global());
    robot::registerLandmarkBehaviours(BehaviourRegistry::global());
    robot::registerMapBehaviours(BehaviourRegistry::global());
  }
  if (options_.map.enabled && registry_->find("BuildMap") == nullptr)
    throw std::invalid_argument(
        "map building needs the behaviour BuildMap in the registry (registerMapBehaviours)");
  NetworkOptions no;
  no.clock = options_.clock;
  no.workers = options_.workers;
  no.trace = &buffer_;
  no.registry = registry_;
  net_ = std::make_unique<Network>(no);
  robot_ = robot::addRobotRepresentations(*net_);
  targets_ = robot::addTargetRepresentations(*net_, options_.targets);
  // Before the supporting behaviours: LookForLandmarks is one, and reads them.
  landmarks_ = robot::addLandmarkRepresentations(*net_, options_.landmarks, options_.camera_mount);
  if (options_.map.enabled) map_ = robot::addMapRepresentation(*net_, options_.map);
  catalog_ = Catalog::fromRegistry(*registry_);
  robot::addRobotToCatalog(catalog_);
  robot::addTargetsToCatalog(catalog_, options_.targets);
  robot::addLandmarksToCatalog(catalog_, options_.landmarks);
  if (map_) robot::addMapToCatalog(catalog_);
  if (options_.trace != nullptr) writer_ = std::make_unique<TraceWriter>(*options_.trace);

  // The default behaviour's type is never a supporting behaviour, even when
  // no default behaviour is placed ("-"): it would drive the rover whenever
  // its trigger changed.
  std::string def = options_.default_behaviour;
  const bool place_default = def != "-";
  if (def.empty() || def == "-")
    def = catalog_.default_behaviour.empty() ? "Wander" : catalog_.default_behaviour;
  if (const BehaviourManifest* m = catalog_.findBehaviour(def)) {
    def = m->name;
    present_.push_back(def);  // plans add it neither
  } else {
    def.clear();
  }
  catalog_.default_behaviour = place_default ? def : "";
  if (options_.supporting) {
    std::vector<std::string> sa;
    for (const auto& r : catalog_.representations()) {
      if (r.role != RepresentationRole::Internal) sa.push_back(r.name);
    }
    for (const std::string& type : completeNetwork(*registry_, sa, {}).supporting) {
      if (type == def) continue;
      InstanceConfig cfg;
      cfg.id = std::string(kOwnIdPrefix) + type;
      supporting_.push_back(&net_->addInstance(type, std::move(cfg)));
      present_.push_back(type);
    }
  }
  if (map_) {
    // Not enumerated: added because map building was asked for.
    InstanceConfig cfg;
    cfg.id = std::string(kOwnIdPrefix) + "BuildMap";
    supporting_.push_back(&net_->addInstance("BuildMap", std::move(cfg)));
    present_.push_back("BuildMap");
  }
  if (place_default && !def.empty()) {
    InstanceConfig cfg;
    cfg.id = std::string(kOwnIdPrefix) + def;
    cfg.reactive = false;  // runs while no mission does: the executive starts and stops it
    default_ = &net_->addInstance(def, std::move(cfg));
    supporting_.push_back(default_);
  }
  net_->start();
  if (default_ != nullptr) net_->activate(*default_);
}

Executive::~Executive() {
  if (mission_ && mission_->report.state == MissionState::Running)
    finish(MissionState::Aborted, "the executive shut down");
  deliver();
  net_.reset();  // stops the workers and timers before the buffer goes
}

uint64_t Executive::ownerOf(const std::string& instance) const {
  if (mission_ && mission_->in_network && mission_->ids.count(instance))
    return mission_->report.mission_id;
  return 0;
}

void Executive::deliver() {
  for (TraceRecord& r : buffer_.drain()) {
    if (r.kind == TraceEvent::Kind::Transition) {
      const uint64_t owner = ownerOf(r.instance);
      if (writer_) writer_->transition(r, owner);
      if (options_.on_transition) options_.on_transition(r, owner);
    } else {
      // The executive's own records name no instance: they belong to the
      // mission that runs.
      uint64_t owner = ownerOf(r.exception.source);
      if (owner == 0 && mission_ && mission_->report.state == MissionState::Running &&
          net_->instance(r.exception.source) == nullptr)
        owner = mission_->report.mission_id;
      if (owner != 0 && mission_ && owner == mission_->report.mission_id) {
        ++mission_->report.exceptions;
        mission_exceptions_.push_back(r.exception);
      }
      if (writer_) writer_->exception(r.exception, owner);
      if (options_.on_exception) options_.on_exception(r.exception, owner);
    }
  }
  if (options_.trace != nullptr) options_.trace->flush();
}

void Executive::announce() {
  if (!mission_) return;
  rejection_is_news_ = false;
  const MissionReport r = report();
  if (writer_) {
    writer_->mission(net_->clock().now(), r.mission_id, r.name, missionStateName(r.state),
                     r.message);
  }
  if (options_.on_mission) options_.on_mission(r);
}

MissionReport Executive::rejected(const std::string& name, const SourceFile& source,
                                  const Diagnostics& diags) {
  MissionReport r;
  r.mission_id = next_id_++;
  r.name = name;
  r.state = MissionState::Rejected;
  r.diagnostics = flatten(source, diags);
  r.diagnostics_text = diags.rendered();
  r.message = std::to_string(diags.errorCount()) + " error" + (diags.errorCount() == 1 ? "" : "s");
  r.started = r.ended = net_->clock().now();
  if (writer_) writer_->mission(r.started, r.mission_id, r.name, "rejected", r.message);
  last_ = r;
  rejection_is_news_ = true;
  if (options_.on_mission) options_.on_mission(r);
  return r;
}

MissionReport Executive::submit(const std::string& name, const std::string& text,
                                const std::string& file, bool keep_pseudo_behaviours) {
  deliver();
  const std::string shown = file.empty() ? (name.empty() ? "mission" : name) : file;
  SourceFile source(shown, text);
  Diagnostics diags(source);
  CompileResult compiled = compileMission(source, catalog_, diags);
  if (!compiled.ok) return rejected(name, source, diags);

  PlanOptions popts;
  popts.optimise = !keep_pseudo_behaviours;
  popts.supporting = options_.supporting;
  popts.default_behaviour = "-";  // the executive's own, in group 0
  popts.present = present_;
  NetworkPlan plan = planNetwork(compiled.graph, catalog_, popts);
  if (!buildable(plan, &compiled.graph, diags)) return rejected(name, source, diags);
  return launch(name, source, diags, std::move(plan), std::move(compiled.graph), nullptr);
}

MissionReport Executive::submitNetwork(const std::string& name, const std::string& text,
                                       const std::string& file) {
  deliver();
  const std::string shown = file.empty() ? (name.empty() ? "network" : name) : file;
  SourceFile source(shown, text);
  Diagnostics diags(source);
  NetworkFile nf;
  if (!loadNetworkFile(source, catalog_, nf, diags)) return rejected(name, source, diags);
  for (const std::string& rep : nf.initialise) {
    if (rep != robot::kTargetList && rep != robot::kCurrentTarget) {
      diags.error(Span{}, "the executive cannot initialise '" + rep + "' (it can: " +
                              robot::kTargetList + ", " + robot::kCurrentTarget + ")");
      return rejected(name, source, diags);
    }
  }
  // A behaviour the executive runs already (a supporting behaviour, the
  // default) is not added twice: the executive's instance serves.
  std::vector<PlanInstance> kept;
  for (PlanInstance& pi : nf.plan.instances) {
    const BehaviourInstance* own = nullptr;
    for (const BehaviourInstance* s : supporting_) {
      if (s != default_ && s->manifest().name == pi.behaviour) own = s;
    }
    if (own == nullptr) {
      kept.push_back(std::move(pi));
      continue;
    }
    diags.warning(Span{}, "'" + pi.id + "': the executive's own instance '" + own->id() +
                              "' is this behaviour (5.3); the network does not add another");
  }
  nf.plan.instances = std::move(kept);
  if (!buildable(nf.plan, nullptr, diags)) return rejected(name, source, diags);
  const std::string shown_name = !name.empty() ? name : !nf.name.empty() ? nf.name : shown;
  return launch(shown_name, source, diags, std::move(nf.plan), ir::Graph{}, &nf);
}

bool Executive::buildable(const NetworkPlan& plan, const ir::Graph* graph, Diagnostics& diags) {
  // Everything the plan binds must exist before the running mission is
  // touched: a mission that cannot be built changes nothing.
  for (const std::string& rep : plan.representations) {
    if (!net_->representation(rep)) {
      diags.error(Span{}, "the mission needs representation '" + rep +
                              "', which this robot does not have");
      return false;
    }
  }
  // And those its behaviours bind by default (an argument may override a
  // slot's default): `build map()` on an executive that builds no map.
  for (const auto& pi : plan.instances) {
    const BehaviourManifest* m = catalog_.findBehaviour(pi.behaviour);
    if (m == nullptr) continue;  // the pseudo-behaviours
    auto bound = [&](const std::string& slot) {
      for (size_t k = 0; k < m->params.size() && k < pi.arguments.size(); ++k) {
        if (m->params[k].slot == slot && pi.arguments[k]) return true;
      }
      return false;
    };
    for (const auto* slots : {&m->inputs, &m->outputs}) {
      for (const SlotSpec& slot : *slots) {
        if (slot.default_rep.empty() || net_->representation(slot.default_rep) || bound(slot.name))
          continue;
        diags.error(graph == nullptr || pi.node == ir::kNoNode ? Span{} : graph->node(pi.node).span,
                    "'" + m->name + "' needs representation '" + slot.default_rep +
                        "', which this robot does not have");
        return false;
      }
    }
  }
  // The executive's own instances keep their ids (a mission's ids are
  // only ever taken by the mission it replaces, whose group goes first).
  for (const auto& pi : plan.instances) {
    if (net_->instance(pi.id) == nullptr) continue;
    bool own = false;
    for (const BehaviourInstance* s : supporting_) own = own || s->id() == pi.id;
    if (own) {
      diags.error(Span{}, "instance id '" + pi.id +
                              "' is taken by one of the executive's own behaviours; rename "
                              "the top-level phase or while that makes it");
      return false;
    }
  }
  return true;
}

MissionReport Executive::launch(const std::string& name, const SourceFile& source,
                                const Diagnostics& diags, NetworkPlan plan, ir::Graph graph,
                                const NetworkFile* network) {
  if (mission_ && mission_->report.state == MissionState::Running)
    finish(MissionState::Preempted, "replaced by mission '" + name + "'", false);
  mission_exceptions_.clear();

  auto m = std::make_unique<Mission>();
  m->report.mission_id = next_id_++;
  m->report.name = name;
  m->report.state = MissionState::Running;
  m->report.diagnostics = flatten(source, diags);  // warnings
  m->report.diagnostics_text = diags.rendered();
  m->group = net_->addGroup();
  for (const auto& pi : plan.instances) m->ids.insert(pi.id);
  std::vector<PlanInstance::Role> roles;
  roles.reserve(plan.instances.size());
  for (const auto& pi : plan.instances) {
    roles.push_back(pi.role);
    if (pi.role == PlanInstance::Role::Mission) m->behaviour_nodes.push_back(pi.node);
  }
  m->graph = std::move(graph);
  mission_ = std::move(m);
  Instantiated made;
  try {
    made = instantiate(std::move(plan), *net_, mission_->group);
    if (network != nullptr && network->until)
      mission_->until = toPredicate(*network->until, *net_, "until");
  } catch (const std::exception& e) {
    net_->removeGroup(mission_->group);
    mission_->report.state = MissionState::Aborted;
    mission_->report.message = std::string("the network could not be built: ") + e.what();
    announce();
    return report();
  }
  mission_->in_network = true;
  for (size_t k = 0; k < made.instances.size(); ++k) {
    if (roles[k] == PlanInstance::Role::Mission) mission_->behaviours.push_back(made.instances[k]);
  }
  mission_->report.instances_total = static_cast<uint32_t>(mission_->behaviours.size());
  mission_->start = made.start;
  mission_->end = made.end;
  if (default_ != nullptr && made.start != nullptr && made.end != nullptr) {
    // 5.3: the default behaviour runs while no mission does.
    TemporalRule stop;
    stop.sources = {made.start};
    stop.event = RuleEvent::Started;
    stop.action = RuleAction::Stop;
    stop.targets = {default_};
    stop.description = "the mission starts: the default behaviour stops";
    net_->addRule(stop);
  }
  if (network != nullptr && default_ != nullptr) {
    // A network has no Start: the default behaviour stops as it is armed.
    const BehaviourState s = default_->status().lifecycle;
    if (s == BehaviourState::Active || s == BehaviourState::Running) net_->stop(*default_);
  }
  net_->start();  // arms the plan's own supporting behaviours, and a network's instances
  mission_->report.started = net_->clock().now();
  announce();
  if (made.start != nullptr) net_->activate(*made.start);
  if (network != nullptr) {
    // Every instance is armed as the network starts: the reactive ones by
    // start() above, the others once here.
    for (BehaviourInstance* inst : made.instances) {
      if (inst->status().lifecycle == BehaviourState::Dormant) net_->activate(*inst);
    }
    // Written afresh once the instances are armed: their daemons see it.
    const Time now = net_->clock().now();
    // The current target first: SelectCurrentTarget starts on the list's
    // change only when there is no current target.
    std::vector<std::string> order;
    for (const char* rep : {robot::kCurrentTarget, robot::kTargetList}) {
      if (std::find(network->initialise.begin(), network->initialise.end(), rep) !=
          network->initialise.end())
        order.emplace_back(rep);
    }
    for (const std::string& rep : order) {
      if (rep == robot::kTargetList) {
        robot::TargetList list;
        for (const auto& t : options_.targets) list.targets.push_back(robot::Target{t});
        targets_.list->set(std::move(list), "executive", now);
      } else if (rep == robot::kCurrentTarget) {
        targets_.current->set(robot::CurrentTarget{}, "executive", now);
      }
    }
  }
  return report();
}

void Executive::finish(MissionState state, const std::string& message, bool resume_default) {
  Mission& m = *mission_;
  if (m.in_network) {
    // Its trace up to here is the mission's; the stops that removing the
    // group makes are too.
    deliver();
    net_->removeGroup(m.group);
    deliver();
    m.in_network = false;
  }
  m.report.state = state;
  m.report.message = message;
  m.report.ended = net_->clock().now();
  m.report.running.clear();
  m.report.phases.clear();
  m.report.whiles.clear();
  announce();
  if (resume_default && default_ != nullptr) {
    const BehaviourState s = default_->status().lifecycle;
    if (s != BehaviourState::Active && s != BehaviourState::Running) net_->activate(*default_);
  }
}

void Executive::cancel(MissionState as, const std::string& message) {
  deliver();
  if (mission_ && mission_->report.state == MissionState::Running) finish(as, message);
}

void Executive::poll() {
  deliver();
  if (!mission_ || mission_->report.state != MissionState::Running) return;
  if (mission_->until) {
    // A network file's: done when its condition holds.
    const Predicate::Result r = mission_->until->evaluate();
    if (!r.error.empty() && r.error != mission_->until_error) {
      mission_->until_error = r.error;
      raise(ExceptionKind::RuntimeError, "until", "the network's 'until' cannot be evaluated: " + r.error);
    }
    if (r.holds) {
      uint32_t ended = 0;
      for (BehaviourInstance* b : mission_->behaviours) ended += b->status().ended() ? 1 : 0;
      mission_->report.instances_ended = ended;
      finish(MissionState::Succeeded, "until " + mission_->until->text());
    }
    return;
  }
  if (mission_->end == nullptr) return;
  if (!mission_->end->status().ended()) return;
  // Counted before the group goes.
  bool failed = false;
  uint32_t ended = 0;
  for (BehaviourInstance* b : mission_->behaviours) {
    const BehaviourStatus s = b->status();
    ended += s.ended() ? 1 : 0;
    failed = failed || s.lifecycle == BehaviourState::Failed;
  }
  mission_->report.instances_ended = ended;
  finish(failed ? MissionState::Failed : MissionState::Succeeded,
         failed ? "a behaviour failed" : "");
}

MissionReport Executive::report() const {
  // A running mission is the news; a rejected submission only when nothing runs.
  if (!mission_ || (rejection_is_news_ && mission_->report.state != MissionState::Running))
    return last_;
  MissionReport r = mission_->report;
  if (!mission_->in_network) return r;
  uint32_t ended = 0;
  std::set<ir::NodeId> around;
  for (size_t k = 0; k < mission_->behaviours.size(); ++k) {
    const BehaviourStatus s = mission_->behaviours[k]->status();
    if (s.ended()) ++ended;
    if (s.lifecycle == BehaviourState::Running) {
      r.running.push_back(mission_->behaviours[k]->id());
      const ir::NodeId n = mission_->behaviour_nodes[k];
      if (n == ir::kNoNode) continue;
      for (ir::NodeId p = mission_->graph.node(n).parent; p != ir::kNoNode;
           p = mission_->graph.node(p).parent)
        around.insert(p);
    }
  }
  r.instances_ended = ended;
  // Outermost first.
  auto depth = [&](ir::NodeId n) {
    int d = 0;
    for (ir::NodeId p = mission_->graph.node(n).parent; p != ir::kNoNode;
         p = mission_->graph.node(p).parent)
      ++d;
    return d;
  };
  std::vector<ir::NodeId> groups(around.begin(), around.end());
  std::stable_sort(groups.begin(), groups.end(),
                   [&](ir::NodeId a, ir::NodeId b) { return depth(a) < depth(b); });
  for (ir::NodeId g : groups) {
    const ir::Node& node = mission_->graph.node(g);
    (node.kind == ir::NodeKind::While ? r.whiles : r.phases).emplace_back(std::string(node.id));
  }
  return r;
}

void Executive::raise(ExceptionKind kind, const std::string& source, const std::string& what,
                      std::vector<std::pair<std::string, Value>> values) {
  ExceptionRecord rec;
  rec.stamp = net_->clock().now();
  rec.kind = kind;
  rec.source = source;
  rec.what = what;
  rec.values = std::move(values);
  net_->exceptions().push(std::move(rec), "executive");
}

}  // namespace sstar::mission
