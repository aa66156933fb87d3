// One interface for every time integrator: the paper's modified Euler, the explicit midpoint
// rule, and SUNDIALS' ERKStep / ARKStep / CVODE methods. An integrator advances an OdeSystem's
// state to exactly the requested output time (the last step is shortened as needed), checks
// the state after every accepted step, and keeps the statistics the driver reports.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "molsph/core/ode_system.hpp"
#include "molsph/core/sundials_handles.hpp"

namespace molsph {

/// How steps are chosen. Exactly one mode is active: a fixed dt, the system's CFL rule, or
/// adaptive error control (rtol with per-block atol).
struct StepControl {
  enum class Mode { cfl, fixed, adaptive };
  Mode mode = Mode::cfl;
  double dt = 0.0;       // Mode::fixed
  double cfl = 0.3;      // Mode::cfl: dt = cfl * (system's stable step), see SphSystem::stable_dt
  double rtol = 1e-6;    // Mode::adaptive
  double atol_velocity = 1e-6, atol_position = 1e-9, atol_density = 1e-3;
  double max_dt = 0.0;      // adaptive: 0 = no limit
  double initial_dt = 0.0;  // adaptive: 0 = let SUNDIALS estimate it
  int controller = -1;      // ERKStep adaptivity method 0-5 (PID, PI, I, ...), -1 = default
  double min_dt = 0.0;      // a step below this floor ends the run as unstable
  long max_steps = 50'000'000;
};

/// SUNDIALS' step-size controllers (ERKStepSetAdaptivityMethod 0-5), by --controller name.
inline constexpr const char* kControllerNames[] = {"pid", "pi", "i", "explicit-gustafsson", "implicit-gustafsson",
                                                   "imex-gustafsson"};

struct IntegratorStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long rejected_steps = 0;
  double last_dt = 0.0;
};

/// What an integrator carries from one step to the next, as a checkpoint keeps it
/// (driver/checkpoint.hpp): the statistics so far and the method's carried vectors (the paper's
/// scheme keeps a_{n-1/2}, Verlet its last derivative, the SUNDIALS tables at a CFL step the
/// derivative their step rule reads). Taken between two steps, never inside one.
struct IntegratorState {
  IntegratorStats stats;
  std::vector<std::vector<double>> vectors;
};

/// What the observer of an accepted (and checked) step is told.
struct AcceptedStep {
  double t;                      // the time reached
  const double* y;               // the state at t, in the system's layout (core/state_layout.hpp)
  const IntegratorStats& stats;  // stats.last_dt is this step's size
  bool ends_on_output;           // the step ended on the requested output time (it may have been shortened to)
};

class Integrator {
 public:
  /// Called after every accepted (and checked) step. It may throw to end the run there (the
  /// driver's interrupt handling and runaway guard do); the state is then valid at step.t.
  using StepObserver = std::function<void(const AcceptedStep& step)>;

  virtual ~Integrator() = default;
  void set_step_observer(StepObserver observer) { observer_ = std::move(observer); }
  [[nodiscard]] virtual std::string name() const = 0;

  /// Takes the system and its initial state; the integrator keeps a reference to both.
  virtual void initialize(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control) = 0;

  /// Advances the state held in `y` (the vector given to initialize) to exactly t_out.
  /// Throws UnstableError (non-finite state, particle out of the domain, step collapse).
  virtual void advance_to(double t_out) = 0;

  [[nodiscard]] virtual double time() const = 0;
  [[nodiscard]] virtual IntegratorStats stats() const = 0;

  /// The state resume() needs to continue from time(), taken between two steps.
  [[nodiscard]] virtual IntegratorState save_state() const = 0;

  /// Instead of initialize(): continues from y0 at t0 with a state saved by save_state() of the
  /// same integrator at t0. The one-step methods (modified Euler, midpoint, Verlet) and every
  /// SUNDIALS table at a fixed or CFL step continue bit for bit; an adaptive SUNDIALS stepper
  /// restarts from y0 with the saved last step as its first one (its error and order history
  /// is lost), so its result agrees with an uninterrupted run within the tolerance only.
  virtual void resume(OdeSystem& system, double t0, SerialVector& y0, const StepControl& control,
                      const IntegratorState& saved) = 0;

 protected:
  /// What every integrator does after an accepted step that reached t (on the way to t_out):
  /// checks the state, enforces the step floor on adaptive steps and the step limit, then tells
  /// the observer. Throws UnstableError naming what failed.
  void accept_step(const OdeSystem& system, double t, const double* y, const StepControl& control,
                   double t_out) const;

 private:
  /// Steps an adaptive stepper may stay below the floor at its start (see accept_step).
  static constexpr long kFloorGrace = 1000;
  StepObserver observer_;
  mutable bool floor_armed_ = false;  // accept_step: a step reached the floor, or the grace ended
};

}  // namespace molsph
