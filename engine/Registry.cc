// The registries' single instances (exported to plugins) and module construction.
#include "engine/Registry.h"

#include <fmt/format.h>

namespace dysmal {

Force::~Force() = default;
Integrator::~Integrator() = default;
Observable::~Observable() = default;
PostStep::~PostStep() = default;

template <class Base>
std::unique_ptr<Base> ModuleRegistry<Base>::create(const std::string& type, Params& p,
                                                   const BuildContext& ctx) const {
  auto it = entries_.find(type);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [k, v] : entries_) known += (known.empty() ? "" : ", ") + k;
    const std::string near = nearest_word(type, names());
    p.fail("type", fmt::format("unknown {} type \"{}\"{}; known types: {}", kind_, type,
                               near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near),
                               known));
  }
  auto module = it->second.make(p, ctx);
  module->type = type;
  return module;
}

ModuleRegistry<Force>& force_registry() {
  static ModuleRegistry<Force> r("force");
  return r;
}
ModuleRegistry<Integrator>& integrator_registry() {
  static ModuleRegistry<Integrator> r("integrator");
  return r;
}
ModuleRegistry<Observable>& observable_registry() {
  static ModuleRegistry<Observable> r("observable");
  return r;
}

ModuleRegistry<PostStep>& post_step_registry() {
  static ModuleRegistry<PostStep> r("post_step");
  return r;
}

namespace {
template <class Base>
std::unique_ptr<Base> make_from(ModuleRegistry<Base>& reg, Params& p, const BuildContext& ctx) {
  const std::string type = p.text("type", std::nullopt);
  auto module = reg.create(type, p, ctx);
  p.finish();
  return module;
}
}  // namespace

std::unique_ptr<Force> make_force(Params& p, const BuildContext& ctx) {
  return make_from(force_registry(), p, ctx);
}
std::unique_ptr<Integrator> make_integrator(Params& p, const BuildContext& ctx) {
  return make_from(integrator_registry(), p, ctx);
}
std::unique_ptr<PostStep> make_post_step(Params& p, const BuildContext& ctx) {
  return make_from(post_step_registry(), p, ctx);
}
std::unique_ptr<Observable> make_observable(Params& p, const BuildContext& ctx) {
  auto o = make_from(observable_registry(), p, ctx);
  return o;
}

}  // namespace dysmal
