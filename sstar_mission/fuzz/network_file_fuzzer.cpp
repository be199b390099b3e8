// libFuzzer target over the network file reader (network_file.h), against
// the thesis's catalog: YAML in any shape, arguments, ids and `until`
// conditions. Built with clang and ASan + UBSan by `make fuzz`, beside the
// compiler's fuzzer. Invariants checked on every input, beyond "no crash,
// no hang":
//  - every diagnostic points inside the text (or at its end) and renders;
//  - a file that loads has unique instance ids, one argument slot per
//    manifest parameter, a sorted list of the representations it names, and
//    an `until` whose text the expression printer can write; its network
//    draws.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>

#include "fuzz_catalog.h"
#include "sstar_mission/network_file.h"

namespace {

using namespace sstar::mission;

Catalog* catalog = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  catalog = sstar::mission::fuzz::thesisCatalog(/*with_figure9=*/false);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  SourceFile src("fuzz.network.yaml", std::string(reinterpret_cast<const char*>(data), size));
  Diagnostics diags(src);
  NetworkFile out;
  const bool ok = loadNetworkFile(src, *catalog, out, diags);
  for (const auto& d : diags.all()) {
    if (d.span.begin > size || d.span.end > size + 1) std::abort();
  }
  (void)diags.rendered();
  if (ok != !diags.hasErrors()) std::abort();
  if (!ok) return 0;
  std::set<std::string> ids;
  for (const auto& i : out.plan.instances) {
    if (i.id.empty() || !ids.insert(i.id).second) std::abort();
    const sstar::BehaviourManifest* m = catalog->findBehaviour(i.behaviour);
    if (m == nullptr || i.arguments.size() != m->params.size()) std::abort();
  }
  if (!std::is_sorted(out.plan.representations.begin(), out.plan.representations.end())) std::abort();
  if (out.until) (void)ir::exprText(*out.until);
  std::ostringstream sink;
  writeNetworkDot(sink, out.plan, *catalog);
  return 0;
}
