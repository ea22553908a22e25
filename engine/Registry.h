// Registries of modules keyed by the JSON "type" a user writes. A module registers itself in its
// own file with DYSMAL_REGISTER_*; plugins loaded at start-up add more the same way.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/Module.h"

namespace dysmal {

template <class Base>
class ModuleRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Base>(Params&, const BuildContext&)>;
  struct Entry {
    Factory make;
    std::string summary;
  };
  explicit ModuleRegistry(std::string kind) : kind_(std::move(kind)) {}

  bool add(const std::string& name, Factory make, std::string summary) {
    if (entries_.count(name)) {
      duplicates_.push_back(name);
      return false;
    }
    entries_[name] = Entry{std::move(make), std::move(summary)};
    return true;
  }
  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : entries_) out.push_back(k);
    return out;
  }
  const std::map<std::string, Entry>& entries() const { return entries_; }
  const std::vector<std::string>& duplicates() const { return duplicates_; }
  const std::string& kind() const { return kind_; }

  // Builds module `type` from p; an unknown type is a ConfigError listing the known ones.
  std::unique_ptr<Base> create(const std::string& type, Params& p, const BuildContext& ctx) const;

 private:
  std::string kind_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> duplicates_;
};

ModuleRegistry<Force>& force_registry();
ModuleRegistry<Integrator>& integrator_registry();
ModuleRegistry<Observable>& observable_registry();
ModuleRegistry<PostStep>& post_step_registry();

// Calls f on every kind's registry, in the order a pipeline runs them (one place that knows the
// kinds: listing, plugin checks).
template <class F>
void for_each_registry(F&& f) {
  f(force_registry());
  f(integrator_registry());
  f(post_step_registry());
  f(observable_registry());
}
// Module names registered twice so far, over all kinds (a plugin that repeats a name).
inline std::size_t duplicate_registrations() {
  std::size_t n = 0;
  for_each_registry([&n](const auto& r) { n += r.duplicates().size(); });
  return n;
}

// Module names registered so far, over all kinds (a plugin must add at least one).
inline std::size_t registered_modules() {
  std::size_t n = 0;
  for_each_registry([&n](const auto& r) { n += r.entries().size(); });
  return n;
}

// Reads p's "type", builds the module and checks that every key of p was understood.
std::unique_ptr<Force> make_force(Params& p, const BuildContext& ctx);
std::unique_ptr<Integrator> make_integrator(Params& p, const BuildContext& ctx);
std::unique_ptr<Observable> make_observable(Params& p, const BuildContext& ctx);
std::unique_ptr<PostStep> make_post_step(Params& p, const BuildContext& ctx);

}  // namespace dysmal

#define DYSMAL_REGISTER_(REGISTRY, BASE, NAME, CLASS, SUMMARY)                               \
  namespace {                                                                                \
  const bool dysmal_registered_##CLASS = ::dysmal::REGISTRY().add(                           \
      NAME,                                                                                  \
      [](::dysmal::Params& p, const ::dysmal::BuildContext& c) -> std::unique_ptr<BASE> {    \
        return std::make_unique<CLASS>(p, c);                                                \
      },                                                                                     \
      SUMMARY);                                                                              \
  }

#define DYSMAL_REGISTER_FORCE(NAME, CLASS, SUMMARY) \
  DYSMAL_REGISTER_(force_registry, ::dysmal::Force, NAME, CLASS, SUMMARY)
#define DYSMAL_REGISTER_INTEGRATOR(NAME, CLASS, SUMMARY) \
  DYSMAL_REGISTER_(integrator_registry, ::dysmal::Integrator, NAME, CLASS, SUMMARY)
#define DYSMAL_REGISTER_OBSERVABLE(NAME, CLASS, SUMMARY) \
  DYSMAL_REGISTER_(observable_registry, ::dysmal::Observable, NAME, CLASS, SUMMARY)
#define DYSMAL_REGISTER_POST_STEP(NAME, CLASS, SUMMARY) \
  DYSMAL_REGISTER_(post_step_registry, ::dysmal::PostStep, NAME, CLASS, SUMMARY)
