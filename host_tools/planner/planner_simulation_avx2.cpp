// planner_simulation_avx2.cpp - the planner's gradient runs compiled for AVX2 (see
// planner_simulation.hpp): the same source as the baseline's, four derivatives per
// instruction instead of two, the same results bit for bit.
#include "planner_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

#include "planner_bspline.hpp"
#include "planner_dual.hpp"
#include "planner_simulation.hpp"

#if SLOSH_PLANNER_AVX2_KERNEL
// Every header is included above: their inline functions and templates keep the baseline
// instruction set; only the functions defined below are compiled for AVX2.
#pragma GCC push_options
#pragma GCC target("avx2")

namespace slosh {
namespace planner {

#include "planner_simulation.inc"

template void PlanProblem::constraints_n<8, kAvx2Kernel>(const double *, double *, double *) const;
template void PlanProblem::constraints_n<16, kAvx2Kernel>(const double *, double *, double *) const;
template void PlanProblem::constraints_n<24, kAvx2Kernel>(const double *, double *, double *) const;
template void PlanProblem::constraints_n<32, kAvx2Kernel>(const double *, double *, double *) const;
template void PlanProblem::constraints_n<48, kAvx2Kernel>(const double *, double *, double *) const;

}  // namespace planner
}  // namespace slosh

#pragma GCC pop_options
#endif
