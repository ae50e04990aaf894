// planner_simulation.hpp - what the planning model's simulation (planner_simulation.inc)
// shares between the units that compile it: the law's basis on the grid and the kernel tags.
//
// The gradient runs (forward sensitivities on Dual<N>) spend their time in loops over the N
// derivatives. The baseline x86-64 build does two of them per instruction (SSE2); the same
// code compiled for AVX2 does four (at -O3, the Release build's level; -O2 vectorises less).
// planner_simulation_avx2.cpp compiles it a second time under `#pragma GCC target("avx2")`
// (not FMA, and both units with -ffp-contract=off: no contraction, the same roundings), and
// PlanProblem::constraints picks that instance where the processor has AVX2 (set_simd_kernel,
// planner_problem.hpp). Everything the AVX2 unit defines is either in an unnamed namespace or
// a template instance tagged kAvx2Kernel, and the headers (included before the pragma) keep
// their inline functions and templates on the baseline instruction set, so no function the
// baseline code calls should be an AVX2 copy: tests/host/check_avx2_symbols.cmake checks the
// object file (no untagged global function with a VEX instruction).
#pragma once

#include <array>
#include <vector>

namespace slosh {
namespace planner {

constexpr int kLawDegree = 5;  // s(tau): quintic B-spline

// The kernel tag of PlanProblem::run and constraints_n.
constexpr int kBaselineKernel = 0;
constexpr int kAvx2Kernel = 1;

// Whether the AVX2 instance is built: 1 or 0 from host_tools/CMakeLists.txt
// (SLOSH_PLANNER_AVX2: GCC on x86-64), the same condition as its symbol check's.
#ifndef SLOSH_PLANNER_AVX2_KERNEL
#error "SLOSH_PLANNER_AVX2_KERNEL is defined by host_tools/CMakeLists.txt"
#endif

// The law's basis at the grid points tau_j = j/(2M), j = 0..2M (steps and half steps).
struct LawGrid {
    std::vector<int> first;  // index of the first non-zero basis function
    std::vector<std::array<double, 6>> b0, b1, b2;
};

LawGrid law_grid(const std::vector<double> &knots, int n_ctrl, int steps);

}  // namespace planner
}  // namespace slosh
