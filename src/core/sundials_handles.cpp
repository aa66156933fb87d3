#include "molsph/core/sundials_handles.hpp"

#include <stdexcept>
#include <utility>

namespace molsph {

SundialsContext::SundialsContext() {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
}

SundialsContext::~SundialsContext() { SUNContext_Free(&ctx_); }

SerialVector::SerialVector(long length, SUNContext ctx) : v_(N_VNew_Serial(length, ctx)) {
  if (!v_) throw std::runtime_error("N_VNew_Serial failed");
  N_VConst(0.0, v_);
}

SerialVector::~SerialVector() {
  if (v_) N_VDestroy(v_);
}

SerialVector::SerialVector(SerialVector&& other) noexcept : v_(std::exchange(other.v_, nullptr)) {}

SerialVector& SerialVector::operator=(SerialVector&& other) noexcept {
  if (this != &other) {
    if (v_) N_VDestroy(v_);
    v_ = std::exchange(other.v_, nullptr);
  }
  return *this;
}

SerialVector SerialVector::clone() const {
  SerialVector copy;
  copy.v_ = N_VClone(v_);
  if (!copy.v_) throw std::runtime_error("N_VClone failed");
  N_VScale(1.0, v_, copy.v_);
  return copy;
}

void SerialVector::copy_from(N_Vector other) {
  if (!v_ || !other || N_VGetLength_Serial(other) != N_VGetLength_Serial(v_))
    throw std::invalid_argument("SerialVector::copy_from: vectors of different lengths");
  N_VScale(1.0, other, v_);  // N_VScale with c = 1 is SUNDIALS' copy (a plain loop, exact)
}

}  // namespace molsph
