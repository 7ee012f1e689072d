/**
 * @file FoamEnsemble.h
 * @brief Statistics over an ensemble of coarsening runs, on a common scaled time, with errors
 * from the spread over the runs.
 *
 * Each run is a SeriesStatistics (SeriesAccumulator over its frames). Its frames are placed on a
 * common clock (by default <A>(t) / <A>(0), which coarsening makes grow from 1 whatever the
 * start's size; or N(0) / N(t), the time, the step) and gathered into clock bins. In each bin a
 * run counts once, with the mean of its frames in that bin, so that the runs are independent
 * samples: a quantity's value is the mean over the runs and its error the standard deviation over
 * them divided by sqrt(runs) (NaN for a single run). With one run and EnsembleOptions::bins = 0
 * the rows are that run's frames, unchanged.
 */
#ifndef FoamEnsemble_h
#define FoamEnsemble_h

#include "FoamStatistics.h"

#include <map>
#include <string>
#include <vector>

namespace foam
{

enum class EnsembleClock
{
  AreaRatio, ///< <A>(t) / <A>(0): mean area over the run's first frame's
  CellRatio, ///< N(0) / N(t)
  Time,      ///< the frames' time
  Step       ///< the frames' step
};

/** Name of a clock (area-ratio, cell-ratio, time, step), and back (false if unknown). */
const char* EnsembleClockName(EnsembleClock clock);
bool ParseEnsembleClock(const std::string& name, EnsembleClock& clock);

struct EnsembleOptions
{
  EnsembleClock clock = EnsembleClock::AreaRatio;
  /** 0: one bin per distinct clock value (runs of the same steps on the time or step clock; one
   *  run on any). Else this many bins from the smallest to the largest clock value, spaced
   *  evenly in its logarithm for the ratio clocks, evenly for time and step. */
  int bins = 0;
};

/** A quantity over the runs: mean, standard error of the mean (NaN below two runs), runs. */
struct EnsembleValue
{
  double mean = 0.0;
  double error = 0.0;
  long long runs = 0;
};
EnsembleValue OverRuns(const std::vector<double>& values);

struct EnsembleRow
{
  double clockLow = 0.0, clockHigh = 0.0; ///< the bin (equal when bins = 0)
  long long runs = 0;                     ///< runs with a frame in the bin
  EnsembleValue clock, time, cells, used, meanArea, mu2;
  std::map<int, EnsembleValue> p; ///< p(n), 0 for a run whose frames have no n-sided cell
};

struct EnsembleStatistics
{
  EnsembleClock clock = EnsembleClock::AreaRatio;
  long long runs = 0;
  std::vector<EnsembleRow> rows; ///< increasing clock
  EnsembleValue vonNeumannSlope; ///< the runs' fitted dA/dt against n - 6 (rateFit)
  EnsembleValue expectedSlope;   ///< (2 pi / 3) gamma kappa of the runs that state it
  EnsembleValue t1PerVanished;   ///< T1 flips over cells lost, of the runs that lost cells
  EnsembleValue t2PerVanished;   ///< T2 removals over cells lost
};

EnsembleStatistics ComputeEnsemble(const std::vector<SeriesStatistics>& runs, const EnsembleOptions& options = {});

} // namespace foam

#endif
