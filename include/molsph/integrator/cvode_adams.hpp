// CVODE's variable-order (1-12) Adams-Moulton method with its fixed-point (functional)
// nonlinear solver: the non-stiff multistep choice of SUNDIALS (Hindmarsh et al. 2005). It is
// adaptive only (--rtol, per-block atol); each step costs about one to three evaluations.
#pragma once

#include <exception>
#include <string>

#include "molsph/core/sundials_handles.hpp"
#include "molsph/integrator/integrator.hpp"

struct _generic_SUNNonlinearSolver;

namespace molsph {

class CvodeAdams final : public Integrator {
 public:
  CvodeAdams() = default;
  ~CvodeAdams() override;
  CvodeAdams(const CvodeAdams&) = delete;
  CvodeAdams& operator=(const CvodeAdams&) = delete;

  [[nodiscard]] std::string name() const override { return "cvode-adams"; }
  void initialize(OdeSystem& system, double t0, N_Vector y0, const StepControl& control) override;
  void advance_to(double t_out) override;
  [[nodiscard]] double time() const override { return t_; }
  [[nodiscard]] IntegratorStats stats() const override;
  [[nodiscard]] IntegratorState save_state() const override { return {stats(), {}}; }
  /// A new CVODE from y0 at t0, at order 1 with the saved last step as its first try: the
  /// Nordsieck history is lost, so the result agrees with an uninterrupted run within rtol only.
  void resume(OdeSystem& system, double t0, N_Vector y0, const StepControl& control,
              const IntegratorState& saved) override;

 private:
  static int rhs_trampoline(double t, N_Vector y, N_Vector ydot, void* user_data);
  static void error_handler(int code, const char* module, const char* function, char* msg, void* data);

  void* mem_ = nullptr;
  _generic_SUNNonlinearSolver* nls_ = nullptr;
  OdeSystem* system_ = nullptr;
  N_Vector y_ = nullptr;
  SerialVector atol_;
  StepControl control_;
  double t_ = 0.0;
  IntegratorStats before_;  // resumed: the statistics of the run up to t0
  std::string last_rhs_error_, last_solver_message_;
  std::exception_ptr pending_;
};

}  // namespace molsph
