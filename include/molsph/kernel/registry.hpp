// Kernels by name. The kernel is a compile-time parameter of every pair loop; this dispatch
// turns the run-time choice (--kernel NAME) into the template instantiation, once, at set-up.
// `Kernels` is the one list: names (`molsph list`, --help, error messages), the dispatch and the
// kernel tests (tests/kernel) are generated from it, so a new kernel is its header and one entry.
#pragma once

#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "molsph/core/error.hpp"
#include "molsph/kernel/cubic_spline.hpp"
#include "molsph/kernel/wendland_c2.hpp"
#include "molsph/kernel/wendland_c4.hpp"

namespace molsph {

/// A list of kernel class templates (each K<Dim> has a static `name`).
template <template <int> class... K>
struct KernelList {};

/// Every kernel --kernel accepts; the first is the default.
using Kernels = KernelList<CubicSpline, WendlandC2, WendlandC4>;

inline const std::vector<std::string>& kernel_names() {
  static const std::vector<std::string> names = []<template <int> class... K>(KernelList<K...>) {
    return std::vector<std::string>{K<2>::name...};
  }(Kernels{});
  return names;
}

namespace detail {
template <int Dim, template <int> class First, template <int> class... Rest, class F>
decltype(auto) dispatch_kernel(const std::string& name, F& f) {
  if (name == First<Dim>::name) return f(static_cast<First<Dim>*>(nullptr));
  if constexpr (sizeof...(Rest) > 0) {
    return dispatch_kernel<Dim, Rest...>(name, f);
  } else {
    throw InputError(fmt::format("unknown kernel '{}' (choose one of: {})", name, fmt::join(kernel_names(), ", ")));
  }
}
template <int Dim, template <int> class... K, class F>
decltype(auto) dispatch_kernel_list(KernelList<K...>, const std::string& name, F& f) {
  return dispatch_kernel<Dim, K...>(name, f);
}
}  // namespace detail

/// Calls f(KernelType<Dim>{}) -- a tag value -- for the named kernel.
template <int Dim, class F>
decltype(auto) with_kernel(const std::string& name, F&& f) {
  return detail::dispatch_kernel_list<Dim>(Kernels{}, name, f);
}

}  // namespace molsph
