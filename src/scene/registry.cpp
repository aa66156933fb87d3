#include <utility>

#include <fmt/format.h>

#include "molsph/core/error.hpp"
#include "molsph/scene/dam_break.hpp"
#include "molsph/scene/dam_break_3d.hpp"
#include "molsph/scene/elliptical_drop.hpp"
#include "molsph/scene/ellipsoidal_drop.hpp"
#include "molsph/scene/hydrostatic_column.hpp"
#include "molsph/scene/scene.hpp"

namespace molsph {

namespace {

std::vector<std::unique_ptr<Scene>>& registry() {
  static std::vector<std::unique_ptr<Scene>> list = [] {
    std::vector<std::unique_ptr<Scene>> l;
    l.push_back(std::make_unique<EllipticalDrop>());
    l.push_back(std::make_unique<DamBreakScene>(false));
    l.push_back(std::make_unique<DamBreakScene>(true));
    l.push_back(std::make_unique<HydrostaticColumnScene>());
    l.push_back(std::make_unique<EllipsoidalDrop>());
    l.push_back(std::make_unique<DamBreak3dScene>());
    return l;
  }();
  return list;
}

}  // namespace

const std::vector<std::unique_ptr<Scene>>& scenes() { return registry(); }

void register_scene(std::unique_ptr<Scene> scene) {
  for (const auto& s : registry())
    if (s->name() == scene->name()) throw InputError(fmt::format("a scene named '{}' exists already", s->name()));
  registry().push_back(std::move(scene));
}

const Scene& find_scene(const std::string& name) {
  std::string names;
  for (const auto& s : scenes()) {
    if (s->name() == name) return *s;
    names += (names.empty() ? "" : ", ") + s->name();
  }
  throw InputError(fmt::format("unknown scene '{}' (choose one of: {})", name, names));
}

}  // namespace molsph
