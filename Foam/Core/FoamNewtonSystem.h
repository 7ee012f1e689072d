/**
 * @file FoamNewtonSystem.h
 * @brief The two systems behind RelaxNewton (FoamNewton.h), behind one small interface: what
 * changes with the topology (Rebuild) and one iteration (Iterate). The loop, the T1 flips, the
 * repairs and the report are RelaxNewton's.
 */
#ifndef FoamNewtonSystem_h
#define FoamNewtonSystem_h

#include "FoamLinearSolver.h"
#include "FoamNewton.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace foam
{

/** FOAMVTK_TRACE_NEWTON=1: on stderr, one line per iteration of a system (each factorization's
 *  shift and inertia, how the line search ended), per residual patch, and each system's linear
 *  solver times at its end. A diagnostic for developers. */
bool TraceNewton();

/** The unknowns a trial step changes, to take it back. */
struct StateCopy
{
  std::vector<Vec2> positions;
  std::vector<double> bulges;
  std::vector<double> pressures;
  /** Periodic, if saved: the films' offsets (a junction wrapped into the rectangle since the
   *  save, Mesh::WrapJunction, changed its films' offsets; without them it would come back a
   *  period away from its films' other ends). */
  std::vector<std::array<int, 2>> offsets;
  void Save(const Mesh& mesh, bool withOffsets = false);
  void Restore(Mesh& mesh) const;
};

/** What one iteration (or a rebuild) did. */
struct IterationResult
{
  bool accepted = false; ///< a step was taken
  bool stalled = false;  ///< the step was cut far back, or none was taken
  double step = 0.0;     ///< the fraction of the full step taken
  std::string failure;   ///< the linear algebra failed (not the step): why
  bool limit = false;    ///< ... because of the memory limit
  /** Refused: the cells that looped at every trial (no shorter step helps them; see Iterate). */
  std::vector<Index> tangled;
};

class NewtonSystem
{
public:
  virtual ~NewtonSystem() = default;
  /** The start, or a new topology: numbering, patterns, symbolic analysis. False: see result. */
  virtual bool Rebuild(IterationResult& result) = 0;
  /** One iteration from the current state. */
  virtual IterationResult Iterate() = 0;
  /** The worst equation now, for failure reports. */
  virtual std::string Worst() const = 0;
  /** After the last iteration (e.g. the periodic pressure gauge). */
  virtual void Finish() {}
  /** A batch of flips was made: the next iteration may expect a saddle. */
  virtual void Flipped() {}
  /** The residual was concentrated and a patch relaxed it (RelaxPatch): the next step's shift
   *  may start low. */
  virtual void Relaxed() {}
  /** The residual norm of the equations at the current state (-1: not known). */
  virtual double Residual() { return -1.0; }
  /** The same without assembling: the state of the last accepted Iterate(). */
  virtual double AssembledResidual() const { return -1.0; }
  /** The cells where the residual is concentrated: those at the fewest equations that carry
   *  `share` of its square, if they are at most `fraction` of the equations (else none). */
  virtual std::vector<Index> HotCells(double share, double fraction) const
  {
    (void)share;
    (void)fraction;
    return {};
  }
  int Factorizations = 0;
  int Analyses = 0;
  int ChordSteps = 0; ///< steps made with an earlier factorization
  int ChordStepsAfterFlips = 0; ///< ... with one made before flips
  int RegionalSteps = 0; ///< steps after which the shift grew around a few cells only
  int InertiaFreeSteps = 0; ///< steps taken at a wrong inertia (NewtonOptions::inertiaFreeSteps)
};

/** The cells whose boundary is one simple counter-clockwise loop now (1), per face. */
void SimpleCells(const Mesh& mesh, std::vector<char>& simple);
/** True if a cell that was simple loops now (a step may not do that), or a bulge left (-pi, pi). */
bool StepBreaksCells(const Mesh& mesh, const std::vector<char>& simple);

/** The cells within `rings` rings of neighbours of the flipped films' four cells (per face, 1
 *  inside; the ghost is never inside and not crossed). */
std::vector<char> PatchAround(const Mesh& mesh, const std::vector<Index>& films, int rings);
/** The cells within `rings` rings of neighbours of the given cells. */
std::vector<char> PatchAroundCells(const Mesh& mesh, const std::vector<Index>& cells, int rings);

/** What a patch relaxation did. */
struct PatchResult
{
  bool converged = false; ///< the patch reached a tenth of the tolerances (else: state restored)
  int iterations = 0;
  int factorizations = 0;
  int unknowns = 0;
  /** Not converged because its last iteration was refused: the cells that looped at every
   *  trial (IterationResult::tangled). */
  std::vector<Index> tangled;
  /** Not converged because a film of the patch collapsed (its chord fell below a quarter of
   *  T_dist, from above): the state is kept, for the film to flip. */
  bool collapsed = false;
  int parts = 1;          ///< RelaxPatchParts: the patch's connected parts
  int partsConverged = 0; ///< ... of them converged (and kept)
  int partsCollapsed = 0; ///< ... of them collapsed (and kept)
};

/**
 * Relaxes the patch (per face, 1 inside) with everything else held: the saddle-point Newton
 * iteration on its junctions (those whose three faces are inside, the ghost counting as inside),
 * its films (between two faces inside) and its cells' multipliers, on a system of its own (the
 * sequential direct solver). No flips. If it does not converge within maxIterations, the state
 * is restored, unless a film of the patch collapsed (PatchResult::collapsed; with T_dist > 0):
 * its topology has no equilibrium, and the relaxation stops there for the film to flip.
 */
PatchResult RelaxPatch(Mesh& mesh, const NewtonOptions& options, const std::vector<char>& patch,
  int maxIterations);

/**
 * RelaxPatch on each connected part of the patch in turn (cells joined by a film between them;
 * the parts share no unknown), each with its own shifts and line search: a part that does not
 * converge is restored alone (or kept where a film collapsed). converged: every part
 * converged; iterations: the most any part took.
 */
PatchResult RelaxPatchParts(Mesh& mesh, const NewtonOptions& options,
  const std::vector<char>& patch, int maxIterations);

std::unique_ptr<NewtonSystem> MakeSaddlePointSystem(
  Mesh& mesh, const NewtonOptions& options, LinearSolver& solver);
std::unique_ptr<NewtonSystem> MakeLevenbergMarquardtSystem(
  Mesh& mesh, const NewtonOptions& options, LinearSolver& solver);

} // namespace foam

#endif
