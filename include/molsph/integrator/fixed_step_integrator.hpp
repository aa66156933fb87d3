// Common driver of the hand-written one-step methods: picks each step from the StepControl
// (fixed dt or the system's CFL rule), shortens the last step to land on t_out exactly, checks
// the state after each step and enforces the step floor. Subclasses implement one step.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "molsph/integrator/integrator.hpp"

namespace molsph {

class FixedStepIntegrator : public Integrator {
 public:
  void initialize(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) override;
  void advance_to(double t_out) override;
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override { return stats_; }
  [[nodiscard]] IntegratorState save_state() const override { return {stats_, carried()}; }
  /// Bit for bit: the carried vectors are restored as they were, no evaluation is made.
  void resume(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control,
              const IntegratorState& saved) override;

 protected:
  /// Called once from initialize(); allocate work arrays here.
  virtual void setup() = 0;
  /// What the next step reads besides y_ (a previous derivative), for a checkpoint.
  [[nodiscard]] virtual std::vector<std::vector<double>> carried() const { return {}; }
  /// Called once from resume() instead of setup(): allocate work arrays and take `vectors`
  /// (as carried() gave them) without evaluating the right-hand side.
  virtual void restore(const std::vector<std::vector<double>>& vectors) = 0;
  /// The derivative to use in the CFL rule at the current state (may evaluate it).
  virtual const double* derivative_for_step_rule() = 0;
  /// Advances y_ by dt from t_.
  virtual void step(double dt) = 0;

  void evaluate(double t, const double* y, double* ydot) {
    system_->rhs(t, y, ydot);
    ++stats_.rhs_evaluations;
  }

  /// The whole state y_, for the kinematic views.
  [[nodiscard]] std::span<double> state() const { return {y_, static_cast<std::size_t>(n_)}; }

  OdeSystem* system_ = nullptr;
  double* y_ = nullptr;
  long n_ = 0;
  std::optional<KinematicLayout> kinematics_;  // the system's, taken once when bound
  double t_ = 0.0;
  StepControl control_;
  IntegratorStats stats_;

 private:
  /// What initialize() and resume() share: refuses adaptive control, binds the system and y0.
  void bind(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control);
};

}  // namespace molsph
