// Network files (docs/network_file.md): a behaviour network written out by
// hand, the thesis's "hard coded networks" of 5.5.1-5.5.2 (figures 10 and
// 11), loaded without the compiler. A YAML file lists behaviour instances;
// each is armed when the network starts and, by default, starts on the first
// relevant change of its trigger representations (its daemon, 4.4) and is
// re-armed after each end, so the behaviours chain through the
// representations they write. `until` says when the network has done its
// work; `initialise` which representations are written afresh when it
// starts (their change is what starts the first behaviour).
//
// The reader checks the file against a catalog (behaviours, parameters,
// representations, symbols) and reports every problem with its line and
// column, like the compiler; it never throws. What it makes is a
// NetworkPlan (netplan.h) of instances and no rules, which instantiate()
// builds and writeNetworkDot() draws.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sstar_mission/catalog.h"
#include "sstar_mission/diagnostics.h"
#include "sstar_mission/ir.h"
#include "sstar_mission/netplan.h"

namespace sstar::mission {

struct NetworkFile {
  std::string name;  ///< `name:`, else empty
  std::string description;
  /// Every instance as PlanInstance::Role::Mission, with its reactive flag,
  /// start mode and period; no rules. `representations` lists what the
  /// arguments, `initialise` and `until` name (sorted).
  NetworkPlan plan;
  /// Representations to write afresh when the network starts, in file order
  /// (catalog names).
  std::vector<std::string> initialise;
  /// The network's work is done when this holds; empty: it runs until it
  /// is replaced or cancelled.
  std::optional<ir::Expr> until;
};

struct NetworkFileLimits {
  size_t max_instances = 10000;
};

/// Reads `file` against `catalog` into `out`. Every problem goes to `diags`
/// (whose source is `file`); returns false if there was any error. Never
/// throws. `out` is complete only when it returns true.
bool loadNetworkFile(const SourceFile& file, const Catalog& catalog, NetworkFile& out,
                     Diagnostics& diags, const NetworkFileLimits& limits = {});

}  // namespace sstar::mission
