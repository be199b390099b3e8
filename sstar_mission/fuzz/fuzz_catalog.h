// The fuzzers' catalog: the thesis's manifest and symbol files (and, for the
// compiler's fuzzer, figure 9's), loaded once at start; a file that does not
// load stops the fuzzer.
#pragma once

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "sstar_mission/catalog.h"

namespace sstar::mission::fuzz {

inline void loadCatalogFile(Catalog& into, const std::string& name, bool manifest) {
  const std::string path = SSTAR_MISSION_DIR "/missions/" + name;
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  SourceFile f(path, ss.str());
  Diagnostics d(f);
  const bool ok = manifest ? loadManifestFile(f, into, d) : loadSymbolFile(f, into, d);
  if (!ok) {
    d.render(std::cerr);
    std::abort();
  }
}

/// The thesis's catalog, with figure 9's behaviours and symbols if asked.
inline Catalog* thesisCatalog(bool with_figure9) {
  auto* c = new Catalog;
  loadCatalogFile(*c, "thesis.manifest.yaml", true);
  if (with_figure9) loadCatalogFile(*c, "figure9.manifest.yaml", true);
  loadCatalogFile(*c, "thesis.symbols.yaml", false);
  if (with_figure9) loadCatalogFile(*c, "figure9.symbols.yaml", false);
  return c;
}

}  // namespace sstar::mission::fuzz
