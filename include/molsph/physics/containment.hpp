// Where fluid may be. A scene with walls declares the region its walls hold the fluid in; a
// particle found outside it after an accepted step means the wall model failed (a particle
// tunnelled through the boundary particles) or the flow threw fluid over the walls, and the run
// ends as unstable with the particle, the place and the time, instead of carrying on with a
// state that no longer describes the scene (issue 4: "zero penetrated and escaped at every
// output, or a clean unstable stop naming why").
#pragma once

#include <Eigen/Core>
#include <string>

namespace molsph {

template <int Dim>
class Containment {
 public:
  virtual ~Containment() = default;
  /// Empty when a particle at x is where the scene's walls hold it; otherwise what is wrong,
  /// as a phrase completing "particle i ...", e.g. "passed through a wall at (x, y)".
  [[nodiscard]] virtual std::string violation(const Eigen::Matrix<double, Dim, 1>& x) const = 0;
};

}  // namespace molsph
