/**
 * @file FoamNewton.h
 * @brief A global Newton (Levenberg-Marquardt) equilibrium solver on all unknowns at once.
 *
 * Same unknowns and equations as RelaxGaussSeidel (FoamEquilibrium.h): junction positions,
 * real-cell pressures and film bulges; relative area errors, two angle errors per junction and a
 * Laplace equation per film. The sparse Jacobian is built by central differences, each unknown
 * perturbing only the equations it enters; each step solves (J^T J + lambda D) dz = -J^T r with a
 * sparse Cholesky factorization (the damping also absorbs the rigid motions and the periodic
 * pressure gauge, which make J singular), lambda adapting to whether the residual fell.
 * Experimental: it is the start of the fast solver; no T1 flips yet.
 */
#ifndef FoamNewton_h
#define FoamNewton_h

#include "FoamEquilibrium.h"

namespace foam
{

/** Iterates until the EquilibriumOptions tolerances hold or maxIterations; sweeps = iterations. */
EquilibriumReport RelaxNewton(Mesh& mesh, const EquilibriumOptions& options, int maxIterations = 100);

} // namespace foam

#endif
