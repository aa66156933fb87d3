// RAII owners for the SUNDIALS objects molsph uses. All direct SUNDIALS object management lives
// here (the context and the serial vectors) and in the stepper adapter
// (integrator/sundials_stepper.hpp), so a SUNDIALS 7 upgrade touches these two alone.
#pragma once

#include <memory>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

namespace molsph {

/// Owns a SUNContext (SUNDIALS >= 6 needs one per simulation).
class SundialsContext {
 public:
  SundialsContext();
  ~SundialsContext();
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  [[nodiscard]] SUNContext get() const { return ctx_; }
  operator SUNContext() const { return ctx_; }  // NOLINT(google-explicit-constructor)

 private:
  SUNContext ctx_ = nullptr;
};

/// Owns a serial N_Vector.
class SerialVector {
 public:
  SerialVector() = default;
  SerialVector(long length, SUNContext ctx);
  ~SerialVector();
  SerialVector(SerialVector&& other) noexcept;
  SerialVector& operator=(SerialVector&& other) noexcept;
  SerialVector(const SerialVector&) = delete;
  SerialVector& operator=(const SerialVector&) = delete;

  /// A new vector of the same length and context holding a copy of the data.
  [[nodiscard]] SerialVector clone() const;
  /// Overwrites this vector's data with `other`'s (same length; no allocation): the driver's
  /// "last good state" copy.
  void copy_from(N_Vector other);

  [[nodiscard]] N_Vector get() const { return v_; }
  operator N_Vector() const { return v_; }  // NOLINT(google-explicit-constructor)
  [[nodiscard]] double* data() const { return N_VGetArrayPointer_Serial(v_); }
  [[nodiscard]] long size() const { return v_ ? static_cast<long>(N_VGetLength_Serial(v_)) : 0; }

 private:
  N_Vector v_ = nullptr;
};

}  // namespace molsph
