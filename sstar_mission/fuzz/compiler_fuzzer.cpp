// libFuzzer target over the whole mission compiler: lexer, parser,
// elaboration against the thesis catalog, the intermediate graph's exports,
// the network planner and the pseudo-behaviour removal. Built with clang and
// ASan + UBSan by `make fuzz` (a short run is part of `make test`).
// Invariants checked on every input, beyond "no crash, no hang":
//  - the token stream ends with exactly one EndOfFile; token spans are in
//    order, non-overlapping and inside the text;
//  - every diagnostic points inside the text (or at its end) and renders;
//  - parsing as the compiler does, pulling tokens from the lexer, reports
//    exactly what lexing the whole text first and then parsing reports, and
//    in the same order (with a small error limit, so that the limit's
//    bookkeeping is exercised too);
//  - a mission that compiles has unique instance ids, every edge joins two
//    nodes of the graph and is listed in both nodes' links, and its plan
//    names only instances it creates;
//  - its plan, with and without the pseudo-behaviours, builds into an
//    sstar_core network that has the catalog's representations and
//    behaviours (each a behaviour that does nothing): no ConfigError, which
//    would be a check the runtime makes and the compiler missed, and every
//    planned instance is in the network under its id.
// A token limit far below the input's size is also lexed and parsed both
// ways, so that the lexer's stop at a limit is exercised.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

#include "fuzz_catalog.h"
#include "sstar_mission/compile.h"
#include "sstar_mission/netplan.h"

namespace {

using namespace sstar::mission;

Catalog* catalog = nullptr;
sstar::BehaviourRegistry* registry = nullptr;

/// Builds `plan` into a fresh network; aborts on anything a compiled
/// mission should not meet.
void buildNetwork(const NetworkPlan& plan) {
  sstar::NetworkOptions o;
  o.clock = std::make_shared<sstar::ManualClock>();
  o.registry = registry;
  o.workers = 1;
  sstar::Network net(o);
  fuzz::addCatalogRepresentations(*catalog, net);
  Instantiated made;
  try {
    made = instantiate(plan, net);
  } catch (const sstar::ConfigError& e) {
    std::cerr << "a compiled mission does not build: " << e.what() << "\n";
    std::abort();
  }
  if (made.instances.size() != plan.instances.size() || made.start == nullptr ||
      made.end == nullptr)
    std::abort();
  for (const auto& i : plan.instances) {
    if (net.instance(i.id) == nullptr) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  catalog = sstar::mission::fuzz::thesisCatalog(/*with_figure9=*/true);
  registry = sstar::mission::fuzz::registryOf(*catalog);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  SourceFile src("fuzz.sstar", std::string(reinterpret_cast<const char*>(data), size));
  Diagnostics diags(src);
  LexerLimits limits;
  limits.max_name_length = 64;
  std::vector<Token> tokens = lex(src, diags, limits);
  if (tokens.empty() || tokens.back().kind != TokenKind::EndOfFile) std::abort();
  uint32_t prev_end = 0;
  for (size_t i = 0; i < tokens.size(); ++i) {
    const Token& t = tokens[i];
    if (t.kind == TokenKind::EndOfFile && i + 1 != tokens.size()) std::abort();
    if (t.span.begin < prev_end || t.span.end < t.span.begin || t.span.end > size) std::abort();
    if (t.kind == TokenKind::Identifier && t.text.size() > limits.max_name_length) std::abort();
    prev_end = t.span.end;
  }

  LexerLimits few_tokens = limits;
  few_tokens.max_tokens = 1 + size / 16;
  for (const LexerLimits* lexer : {&limits, &few_tokens}) {
    for (size_t max_errors : {size_t{3}, size_t{100}}) {
      Diagnostics first(src, max_errors), streamed(src, max_errors);
      std::vector<Token> all = lex(src, first, *lexer);
      (void)parse(all, first);
      size_t count = 0;
      (void)parse(src, streamed, *lexer, ParserLimits{}, &count);
      if (count != all.size() || first.errorCount() != streamed.errorCount() ||
          first.rendered() != streamed.rendered())
        std::abort();
    }
  }

  Diagnostics full(src);
  CompileOptions options;
  options.lexer = limits;
  options.elaborate.max_nodes = 20000;  // keep each input fast
  CompileResult r = compileMission(src, *catalog, full, options);
  for (const auto* ds : {&diags, &full}) {
    for (const auto& d : ds->all()) {
      if (d.span.begin > size || d.span.end > size + 1) std::abort();
    }
    (void)ds->rendered();
  }
  if (!r.ok) return 0;

  const ir::Graph& g = r.graph;
  std::set<std::string> ids;
  for (const auto& n : g.nodes()) {
    if (n.id.empty() || !ids.emplace(n.id).second) std::abort();
  }
  for (uint32_t e = 0; e < g.edges().size(); ++e) {
    const ir::Edge& edge = g.edges()[e];
    if (edge.from >= g.nodes().size() || edge.to >= g.nodes().size()) std::abort();
    const ir::EdgeRange out = g.out(edge.from);
    const ir::EdgeRange in = g.in(edge.to);
    if (std::find(out.begin(), out.end(), e) == out.end()) std::abort();
    if (std::find(in.begin(), in.end(), e) == in.end()) std::abort();
  }
  std::ostringstream sink;
  ir::writeJson(sink, g, src);
  ir::writeDot(sink, g);

  for (bool optimise : {false, true}) {
    PlanOptions po;
    po.optimise = optimise;
    NetworkPlan plan = planNetwork(g, *catalog, po);
    std::set<std::string> made;
    for (const auto& i : plan.instances) {
      if (!made.insert(i.id).second) std::abort();
    }
    for (const auto& rule : plan.rules) {
      for (const auto* list : {&rule.sources, &rule.targets, &rule.unless_activated}) {
        for (uint32_t k : *list) {
          if (k >= plan.instances.size()) std::abort();
        }
      }
      if (rule.sources.empty() || rule.targets.empty()) std::abort();
    }
    writeNetworkDot(sink, plan, *catalog);
    buildNetwork(plan);
  }
  return 0;
}
