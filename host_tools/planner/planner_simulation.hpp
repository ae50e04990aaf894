// planner_simulation.hpp - what the planning model's simulation (planner_simulation.inc)
// shares between the units that compile it: the law's basis on the grid and the kernel tags.
//
// The gradient runs (forward sensitivities on Dual<N>) spend their time in loops over the N
// derivatives. The baseline x86-64 build does two of them per instruction (SSE2); the same
// code compiled for AVX2 does four. planner_simulation_avx2.cpp compiles it a second time
// under `#pragma GCC target("avx2")` (not FMA: no contraction, the same roundings), and
// PlanProblem::constraints picks that instance where the processor has AVX2 (set_simd_kernel,
// planner_problem.hpp). Everything the AVX2 unit defines is either in an unnamed namespace or
// a template instance tagged kAvx2Kernel, so no function the baseline code calls can be the
// AVX2 copy (tests/host/check_avx2_symbols.cmake checks the object file for it).
#pragma once

#include <array>
#include <vector>

namespace slosh {
namespace planner {

constexpr int kLawDegree = 5;  // s(tau): quintic B-spline

// The kernel tag of PlanProblem::run and constraints_n.
constexpr int kBaselineKernel = 0;
constexpr int kAvx2Kernel = 1;

// Whether this compiler and target build the AVX2 instance (GCC on x86-64).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SLOSH_PLANNER_AVX2_KERNEL 1
#else
#define SLOSH_PLANNER_AVX2_KERNEL 0
#endif

// The law's basis at the grid points tau_j = j/(2M), j = 0..2M (steps and half steps).
struct LawGrid {
    std::vector<int> first;  // index of the first non-zero basis function
    std::vector<std::array<double, 6>> b0, b1, b2;
};

LawGrid law_grid(const std::vector<double> &knots, int n_ctrl, int steps);

}  // namespace planner
}  // namespace slosh
