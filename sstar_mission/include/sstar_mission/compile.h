// The compiler's front door: mission text to intermediate graph, with every
// diagnostic collected and each phase timed (for `sstar_missionc --stats`).
#pragma once

#include "sstar_mission/catalog.h"
#include "sstar_mission/diagnostics.h"
#include "sstar_mission/elaborate.h"
#include "sstar_mission/ir.h"
#include "sstar_mission/lexer.h"
#include "sstar_mission/parser.h"

namespace sstar::mission {

struct CompileOptions {
  LexerLimits lexer;
  ParserLimits parser;
  ElaborateLimits elaborate;
};

struct CompileStats {
  size_t bytes = 0;
  size_t tokens = 0;
  ElaborateStats elaborate;
  size_t nodes = 0;
  size_t edges = 0;
  /// The parser pulls its tokens from the lexer, so parse_ms includes lexing
  /// and lex_ms is 0 (kept for the tools that print both).
  double lex_ms = 0, parse_ms = 0, elaborate_ms = 0;
};

struct CompileResult {
  ir::Graph graph;  ///< meaningful only when ok
  bool ok = false;  ///< no errors
  CompileStats stats;
};

/// Lexes, parses and elaborates `source`; diagnostics go to `diags` (whose
/// source must be `source`).
CompileResult compileMission(const SourceFile& source, const Catalog& catalog, Diagnostics& diags,
                             const CompileOptions& options = {});

}  // namespace sstar::mission
