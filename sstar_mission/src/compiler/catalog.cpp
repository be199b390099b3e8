#include "sstar_mission/catalog.h"

#include <cctype>
#include <string_view>

#include "sstar_core/registry.h"

namespace sstar::mission {

namespace {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

bool isSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// The part shared by both keys: words joined, then the prefix ("b_" or
// "r_", either case) dropped, then case and underscores folded. The prefix
// goes only when something follows it, so that "B_" alone still has a key.
std::string foldName(const std::string& written, char prefix) {
  std::string joined;
  joined.reserve(written.size());
  for (char c : written) {
    if (!isSpace(c)) joined.push_back(c);
  }
  std::string_view rest(joined);
  if (rest.size() > 2 && lower(rest[0]) == prefix && rest[1] == '_') rest.remove_prefix(2);
  std::string key;
  key.reserve(rest.size());
  for (char c : rest) {
    if (c != '_') key.push_back(lower(c));
  }
  return key;
}

bool endsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

const size_t* findIn(const std::map<std::string, size_t>& m, const std::string& k) {
  auto it = m.find(k);
  return it == m.end() ? nullptr : &it->second;
}

}  // namespace

std::string behaviourKey(const std::string& written) {
  std::string key = foldName(written, 'b');
  // The thesis's 5.5 names ("B_GoToTargetBehaviour") and its 3.1.5 names
  // ("goto target") must meet; the suffix alone stays a name of its own.
  for (std::string_view suffix : {std::string_view("behaviour"), std::string_view("behavior")}) {
    if (key.size() > suffix.size() && endsWith(key, suffix)) {
      key.resize(key.size() - suffix.size());
      break;
    }
  }
  return key;
}

std::string representationKey(const std::string& written) { return foldName(written, 'r'); }

std::string Catalog::addBehaviour(BehaviourManifest manifest) {
  const std::string key = behaviourKey(manifest.name);
  std::string clash;
  if (const size_t* k = findIn(behaviour_keys_, key)) {
    if (behaviours_[*k].name != manifest.name) clash = behaviours_[*k].name;
  }
  if (const size_t* i = findIn(behaviour_names_, manifest.name)) {
    behaviours_[*i] = std::move(manifest);
    return clash;
  }
  const size_t index = behaviours_.size();
  behaviour_names_.emplace(manifest.name, index);
  behaviour_keys_.emplace(key, index);  // keeps an earlier owner of the key
  behaviours_.push_back(std::move(manifest));
  return clash;
}

void Catalog::addRepresentation(RepresentationInfo rep) {
  if (const size_t* i = findIn(representation_names_, rep.name)) {
    representations_[*i] = std::move(rep);
    return;
  }
  const size_t index = representations_.size();
  representation_names_.emplace(rep.name, index);
  representation_keys_.emplace(representationKey(rep.name), index);
  representations_.push_back(std::move(rep));
}

void Catalog::addSymbol(SymbolInfo symbol) {
  if (const size_t* i = findIn(symbol_names_, symbol.name)) {
    symbols_[*i] = std::move(symbol);
    return;
  }
  symbol_names_.emplace(symbol.name, symbols_.size());
  symbols_.push_back(std::move(symbol));
}

const BehaviourManifest* Catalog::findBehaviour(const std::string& written) const {
  if (const size_t* i = findIn(behaviour_names_, written)) return &behaviours_[*i];
  if (const size_t* i = findIn(behaviour_keys_, behaviourKey(written))) return &behaviours_[*i];
  return nullptr;
}

const RepresentationInfo* Catalog::findRepresentation(const std::string& written) const {
  if (const size_t* i = findIn(representation_names_, written)) return &representations_[*i];
  if (const size_t* i = findIn(representation_keys_, representationKey(written))) {
    return &representations_[*i];
  }
  return nullptr;
}

const SymbolInfo* Catalog::findSymbol(const std::string& name) const {
  const size_t* i = findIn(symbol_names_, name);
  return i ? &symbols_[*i] : nullptr;
}

std::vector<std::string> Catalog::behaviourNames() const {
  std::vector<std::string> names;
  names.reserve(behaviours_.size());
  for (const auto& b : behaviours_) names.push_back(b.name);
  return names;
}

std::vector<std::string> Catalog::representationNames() const {
  std::vector<std::string> names;
  names.reserve(representations_.size());
  for (const auto& r : representations_) names.push_back(r.name);
  return names;
}

std::vector<std::string> Catalog::symbolNames() const {
  std::vector<std::string> names;
  names.reserve(symbols_.size());
  for (const auto& s : symbols_) names.push_back(s.name);
  return names;
}

Catalog Catalog::fromRegistry(const BehaviourRegistry& registry) {
  Catalog catalog;
  // The pseudo-behaviours are the compiler's own building blocks (5.2.2):
  // a mission never names them, and "sstar::" is not a name it could write.
  constexpr std::string_view kInternal = "sstar::";
  for (const std::string& name : registry.names()) {
    if (name.compare(0, kInternal.size(), kInternal) == 0) continue;
    if (const BehaviourRegistry::Entry* entry = registry.find(name)) {
      catalog.addBehaviour(entry->manifest);
    }
  }
  return catalog;
}

}  // namespace sstar::mission
