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
 * A step that would make a simple cell's boundary loop (CellTurning other than 2 pi) is refused:
 * such states can meet every equation and still be no foam.
 * With EquilibriumOptions::t1Distance > 0, films shorter than it that have shrunk in two
 * successive iterations flip (FoamTopology.h) between steps; a new film rests t1Cooldown
 * iterations, flips back only below t1Distance / 2 and then never again in the same solve (no
 * film flips back and forth; the report counts flip-backs and refusals). A flip that would make
 * one of its four cells loop is undone and retried at half and double length. This relaxes raw
 * Poisson-Voronoi networks: 1000 cells in about 30 iterations with 60-110 flips.
 */
#ifndef FoamNewton_h
#define FoamNewton_h

#include "FoamEquilibrium.h"

#include <Eigen/SparseCore>

namespace foam
{

/** Iterates until the EquilibriumOptions tolerances hold or maxIterations; sweeps = iterations. */
EquilibriumReport RelaxNewton(Mesh& mesh, const EquilibriumOptions& options, int maxIterations = 100);

/** The Newton system's Jacobian in closed form and by central differences (for tests). */
void NewtonJacobians(Mesh& mesh, double gamma, Eigen::SparseMatrix<double>& analytic,
  Eigen::SparseMatrix<double>& differences);

} // namespace foam

#endif
