#include "sstar_mission/compile.h"

#include <chrono>

namespace sstar::mission {

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

CompileResult compileMission(const SourceFile& source, const Catalog& catalog, Diagnostics& diags,
                             const CompileOptions& options) {
  CompileResult r;
  r.stats.bytes = source.text().size();
  // The parser pulls tokens from the lexer (a big mission's token vector
  // would cost more than lexing it), so the lexer's time is in parse_ms.
  auto t0 = std::chrono::steady_clock::now();
  ast::Mission mission = parse(source, diags, options.lexer, options.parser, &r.stats.tokens);
  r.stats.parse_ms = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  r.graph = elaborate(mission, catalog, diags, options.elaborate, &r.stats.elaborate);
  r.stats.elaborate_ms = msSince(t0);
  r.ok = !diags.hasErrors();
  r.stats.nodes = r.graph.nodes().size();
  r.stats.edges = r.graph.edges().size();
  return r;
}

}  // namespace sstar::mission
