// The behaviour registry: behaviour types by name, each with its manifest and
// a factory. Packages add their behaviours without editing sstar_core:
//
//   class Wander : public sstar::PureBehaviour {
//    public:
//     static sstar::BehaviourManifest manifest();
//     sstar::CycleResult cycle(sstar::CycleContext& ctx) override;
//   };
//   SSTAR_REGISTER_BEHAVIOUR(Wander);   // in a .cpp of a shared library
//
// or explicitly: registry.add<Wander>();
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "sstar_core/behaviour.h"
#include "sstar_core/manifest.h"

namespace sstar {

struct InstanceConfig;

namespace detail {
template <class B, class = void>
struct HasManifest : std::false_type {};
template <class B>
struct HasManifest<B, std::void_t<decltype(B::manifest())>>
    : std::is_convertible<decltype(B::manifest()), BehaviourManifest> {};
}  // namespace detail

class BehaviourRegistry {
 public:
  using Factory = std::function<std::unique_ptr<PureBehaviour>(const InstanceConfig&)>;
  struct Entry {
    BehaviourManifest manifest;
    Factory factory;
  };

  /// The process-wide registry; holds the runtime's own pseudo-behaviours
  /// (sstar::Start, sstar::End, sstar::WhileEnsure) from the start.
  static BehaviourRegistry& global();

  /// A registry with the runtime's pseudo-behaviours only.
  BehaviourRegistry();

  /// Adds a behaviour type. Throws std::invalid_argument naming the behaviour
  /// when the manifest is inconsistent or the name is taken.
  void add(BehaviourManifest manifest, Factory factory);

  /// Adds B, which must derive from PureBehaviour, declare
  /// `static BehaviourManifest manifest();` and be constructible from
  /// `const InstanceConfig&` or by default.
  template <class B>
  void add() {
    static_assert(std::is_base_of_v<PureBehaviour, B>,
                  "SSTAR_REGISTER_BEHAVIOUR: the type must derive from sstar::PureBehaviour");
    static_assert(detail::HasManifest<B>::value,
                  "SSTAR_REGISTER_BEHAVIOUR: the type must declare "
                  "`static sstar::BehaviourManifest manifest();`");
    static_assert(
        std::is_constructible_v<B, const InstanceConfig&> || std::is_default_constructible_v<B>,
        "SSTAR_REGISTER_BEHAVIOUR: the type must be constructible from "
        "`const sstar::InstanceConfig&` or by default");
    add(B::manifest(), [](const InstanceConfig& cfg) -> std::unique_ptr<PureBehaviour> {
      if constexpr (std::is_constructible_v<B, const InstanceConfig&>) {
        return std::make_unique<B>(cfg);
      } else {
        (void)cfg;
        return std::make_unique<B>();
      }
    });
  }

  /// nullptr when unknown. Entries are never removed: the pointer stays valid.
  const Entry* find(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  mutable std::mutex lock_;
  std::map<std::string, std::unique_ptr<Entry>, std::less<>> entries_;  // sorted, for names()
  // The same entries hashed, keyed by the entries' own names, for find():
  // a compiled mission looks its behaviour type up a million times, and the
  // map's string compares cost more than a hash.
  std::unordered_map<std::string_view, const Entry*> index_;
};

/// Names of the runtime's pseudo-behaviours.
inline constexpr const char* kStartBehaviour = "sstar::Start";
inline constexpr const char* kEndBehaviour = "sstar::End";
inline constexpr const char* kWhileEnsureBehaviour = "sstar::WhileEnsure";

}  // namespace sstar

#define SSTAR_REGISTER_BEHAVIOUR_CONCAT2(a, b) a##b
#define SSTAR_REGISTER_BEHAVIOUR_CONCAT(a, b) SSTAR_REGISTER_BEHAVIOUR_CONCAT2(a, b)
/// Registers a behaviour type in the global registry during static
/// initialisation of the library that contains this line.
#define SSTAR_REGISTER_BEHAVIOUR(Type)                                                  \
  static const bool SSTAR_REGISTER_BEHAVIOUR_CONCAT(sstar_registered_, __LINE__) = [] { \
    ::sstar::BehaviourRegistry::global().add<Type>();                                   \
    return true;                                                                        \
  }()
