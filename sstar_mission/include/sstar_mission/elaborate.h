// Elaboration: checks a parsed mission against the catalog (behaviour
// manifests, representations, symbols) and builds the intermediate graph,
// inlining every phase and while use (thesis 5.1.4-5.1.6).
//
// Checks (each with a diagnostic naming the spot): unknown behaviours,
// representations, symbols, phases and whiles (with "did you mean");
// argument count, kinds, types and units; use before definition; recursion;
// a redefinition (a warning: the later definition shadows the earlier one
// from its end on); a behaviour both required and prohibited in one ensure
// clause; nested-ensure contradictions (a block prohibits what runs inside it
// or what an enclosing block requires); steps that can never end, so the
// steps after them never run (a warning); and the size that inlining may
// expand to.
#pragma once

#include <cstddef>
#include <cstdint>

#include "sstar_mission/ast.h"
#include "sstar_mission/catalog.h"
#include "sstar_mission/diagnostics.h"
#include "sstar_mission/ir.h"

namespace sstar::mission {

struct ElaborateLimits {
  /// Nodes the graph may have after inlining: a phase that uses a phase
  /// twice, 30 levels deep, would be 2^30 copies.
  uint64_t max_nodes = 4'000'000;
  /// Levels of groups (phase and while instances, and the anonymous groups
  /// of composite operands) one inside another after inlining: a chain of
  /// phases that each use the one before is never nested in the text, but
  /// is this deep. Building and walking the graph recurses once per level.
  /// 256 levels take about half a megabyte of stack (more under
  /// AddressSanitizer); a thread's default is 8 MiB.
  uint32_t max_depth = 256;
};

struct ElaborateStats {
  size_t definitions = 0;
  size_t uses = 0;
  size_t calls = 0;  ///< behaviour calls in the source (before inlining)
};

/// Checks `mission` and builds its graph. Problems go to `diags`; the graph
/// is only meaningful when `diags` has no errors (it is empty otherwise).
ir::Graph elaborate(const ast::Mission& mission, const Catalog& catalog, Diagnostics& diags,
                    const ElaborateLimits& limits = {}, ElaborateStats* stats = nullptr);

}  // namespace sstar::mission
