// The fuzzers' catalog: the thesis's manifest and symbol files (and, for the
// compiler's fuzzer, figure 9's), loaded once at start; a file that does not
// load stops the fuzzer.
#pragma once

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "sstar_core/network.h"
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

/// A representation as the catalog describes it: its name, type and fields
/// (each the zero of its type), so that a plan binds and a predicate reads
/// it as it would the robot's own.
class CatalogRepresentation : public sstar::Representation {
 public:
  explicit CatalogRepresentation(const RepresentationInfo& info)
      : Representation(info.name, info.type) {
    for (const FieldInfo& f : info.fields) {
      sstar::Value zero = f.type == "bool"     ? sstar::Value(false)
                          : f.type == "int"    ? sstar::Value(0)
                          : f.type == "string" ? sstar::Value(std::string())
                                               : sstar::Value(0.0);
      fields_.emplace_back(f.name, std::move(zero));
    }
  }
  std::vector<std::string> fieldNames() const override {
    std::vector<std::string> out;
    for (const auto& f : fields_) out.push_back(f.first);
    return out;
  }

 protected:
  std::optional<sstar::Value> fieldLocked(std::string_view name) const override {
    for (const auto& f : fields_) {
      if (f.first == name) return f.second;
    }
    return std::nullopt;
  }
  void fieldsLocked(std::vector<std::pair<std::string, sstar::Value>>& out) const override {
    out.insert(out.end(), fields_.begin(), fields_.end());
  }

 private:
  std::vector<std::pair<std::string, sstar::Value>> fields_;
};

/// A behaviour known only by its manifest: never run (the fuzzer builds
/// networks, it does not start them).
class Idle : public sstar::PureBehaviour {
 public:
  sstar::CycleResult cycle(sstar::CycleContext&) override { return sstar::CycleResult::Continue; }
};

/// Every behaviour of the catalog, each made as an Idle.
inline sstar::BehaviourRegistry* registryOf(const Catalog& catalog) {
  auto* r = new sstar::BehaviourRegistry;
  for (const sstar::BehaviourManifest& m : catalog.behaviours()) {
    r->add(m, [](const sstar::InstanceConfig&) { return std::make_unique<Idle>(); });
  }
  return r;
}

/// Every representation of the catalog, added to `net`.
inline void addCatalogRepresentations(const Catalog& catalog, sstar::Network& net) {
  for (const RepresentationInfo& info : catalog.representations()) {
    net.addRepresentation(std::make_shared<CatalogRepresentation>(info));
  }
}

}  // namespace sstar::mission::fuzz
