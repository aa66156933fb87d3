// Uniform gravity, the body force f of eq. (1) in the dam break (sec. 7.2): the same
// acceleration g for every fluid particle. A scene that wants it adds it to its SceneSetup;
// a scene that does not (the drop of sec. 7.1) never evaluates it.
#pragma once

#include <Eigen/Core>

#include "molsph/core/parallel.hpp"
#include "molsph/physics/body_force.hpp"

namespace molsph {

template <int Dim>
class Gravity final : public BodyForce<Dim> {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;

  explicit Gravity(const Vector& g) : g_(g) {}
  /// Gravity of magnitude g along the last axis, downwards: -y in 2-D (the paper's examples),
  /// -z in 3-D.
  static Gravity downward(double g) {
    Vector v = Vector::Zero();
    v[Dim - 1] = -g;
    return Gravity(v);
  }

  [[nodiscard]] const char* name() const override { return "gravity"; }
  [[nodiscard]] const Vector& acceleration() const { return g_; }

  void add(double, const ConstStateView<Dim>&,
           Eigen::Ref<Eigen::Matrix<double, Dim, Eigen::Dynamic>> acceleration) override {
    parallel::for_blocks(acceleration.cols(), [&](long begin, long end) {
      acceleration.middleCols(begin, end - begin).colwise() += g_;
    });
  }

 private:
  Vector g_;
};

}  // namespace molsph
