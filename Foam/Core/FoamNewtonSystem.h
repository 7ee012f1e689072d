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

#include <memory>
#include <string>
#include <vector>

namespace foam
{

/** The unknowns a trial step changes, to take it back. */
struct StateCopy
{
  std::vector<Vec2> positions;
  std::vector<double> bulges;
  std::vector<double> pressures;
  void Save(const Mesh& mesh);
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
  int Factorizations = 0;
  int Analyses = 0;
  int ChordSteps = 0; ///< steps made with an earlier factorization
};

/** The cells whose boundary is one simple counter-clockwise loop now (1), per face. */
void SimpleCells(const Mesh& mesh, std::vector<char>& simple);
/** True if a cell that was simple loops now (a step may not do that), or a bulge left (-pi, pi). */
bool StepBreaksCells(const Mesh& mesh, const std::vector<char>& simple);

std::unique_ptr<NewtonSystem> MakeSaddlePointSystem(
  Mesh& mesh, const NewtonOptions& options, LinearSolver& solver);
std::unique_ptr<NewtonSystem> MakeLevenbergMarquardtSystem(
  Mesh& mesh, const NewtonOptions& options, LinearSolver& solver);

} // namespace foam

#endif
