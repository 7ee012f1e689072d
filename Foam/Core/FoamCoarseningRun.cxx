#include "FoamCoarseningRun.h"

#include "FoamText.h"

namespace foam
{

CoarseningRun::CoarseningRun(const CoarseningOptions& options)
  : O(options)
{
}

bool CoarseningRun::Start(
  Mesh mesh, int step, double time, long long t1Total, long long t2Total, std::string* why)
{
  const std::string options = CheckCoarseningOptions(this->O);
  if (!options.empty())
  {
    return Fail(why, options);
  }
  const std::string solvable = CheckSolvable(mesh, this->O.newton);
  if (!solvable.empty())
  {
    return Fail(why, "the start network cannot be relaxed: " + solvable);
  }
  this->M = std::move(mesh);
  this->StepNumber = step;
  this->T = time;
  this->T1Total = t1Total;
  this->T2Total = t2Total;
  this->Last = StepReport();
  this->Last.equilibrium = PrepareStart(this->M, this->O);
  if (!this->Last.equilibrium.converged)
  {
    return Fail(why, "the start network does not reach equilibrium: " +
        (this->Last.equilibrium.failure.empty() ? this->Last.equilibrium.ToString()
                                                : this->Last.equilibrium.failure));
  }
  this->T1Total += this->Last.T1(); // the flips of its relaxation, if it needed one
  this->Invalid = false;
  this->IdleSteps = 0;
  this->Reason.clear();
  this->Over = CoarseningEnded(this->M, &this->Reason);
  return true;
}

CoarseningRun::Status CoarseningRun::Advance()
{
  if (this->Over)
  {
    return Status::Ended;
  }
  CoarseningOptions o = this->O;
  o.collapse.swap(this->Collapse);
  this->Collapse.clear();
  this->Previous = this->M;
  StepReport report = CoarseningStep(this->M, o, &this->Previous);
  if (!report.equilibrium.converged && !report.blocked.empty())
  {
    // The end of what this model can coarsen (e.g. a cell that would have to wrap around the
    // torus): the run ends at the last equilibrium, which stays the state.
    this->Reason = Cat(this->Previous.NumberOfCells(),
      " cells are left and the foam cannot coarsen further (in step ", this->StepNumber + 1, ", ",
      report.blocked, "; the solve: ", report.equilibrium.failure, ")");
    std::swap(this->M, this->Previous);
    this->Over = true;
    return Status::Ended;
  }
  if (!report.invalid.empty())
  {
    // The state stays the last valid one (the previous step's), which the caller can write.
    this->Reason = Cat("step ", this->StepNumber + 1, " left an invalid network: ", report.invalid);
    std::swap(this->M, this->Previous);
    this->Invalid = true;
    this->Over = true;
    return Status::Failed;
  }
  this->Last = report;
  ++this->StepNumber;
  this->T += o.dt;
  this->T1Total += report.T1();
  this->T2Total += report.T2();
  if (!report.equilibrium.converged)
  {
    this->Reason = Cat("step ", this->StepNumber, " did not reach equilibrium: ",
      report.equilibrium.failure);
    this->Over = true;
    return Status::Failed;
  }
  this->Over = CoarseningEnded(this->M, &this->Reason);
  // A step that only refused removals and moved nothing leaves the same state for the next
  // one (e.g. two 4-sided cells on a torus that can shrink no further): after IdleStepsToEnd
  // such steps the run ends there.
  const bool idle = report.refused > 0 && report.T1() == 0 && report.T2() == 0 &&
    report.equilibrium.sweeps == 0;
  this->IdleSteps = idle ? this->IdleSteps + 1 : 0;
  if (!this->Over && this->IdleSteps >= IdleStepsToEnd)
  {
    this->Over = true;
    this->Reason = Cat(this->M.NumberOfCells(), " cells are left and the foam cannot coarsen "
      "further: for ", IdleStepsToEnd, " steps every removal of a small cell was refused and "
      "nothing else changed");
  }
  return Status::Stepped;
}

} // namespace foam
