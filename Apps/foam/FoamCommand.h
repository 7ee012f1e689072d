/**
 * @file FoamCommand.h
 * @brief Shared plumbing of the foam subcommands: options from the command line and a config file.
 */
#ifndef FoamCommand_h
#define FoamCommand_h

#include "FoamCoarsening.h"
#include "FoamEquilibrium.h"
#include "FoamMesh.h"
#include "FoamNewton.h"

#include <boost/program_options.hpp>

#include <string>

namespace foam
{
struct RunParameters;
namespace app
{
namespace po = boost::program_options;

/** A failure the user must see: printed as one line "foam CMD: error: ...", exit code 2. */
struct UsageError
{
  std::string message;
};

/**
 * Parses argv (after the subcommand name) into vm, with --help and --config FILE added to the
 * options. Returns false when --help was printed.
 */
bool ParseOptions(const std::string& command, const std::string& synopsis,
  po::options_description& options, int argc, char** argv, po::variables_map& vm,
  const po::positional_options_description* positional = nullptr);

/** True when the option was given by the user (command line or config file). */
inline bool Given(const po::variables_map& vm, const char* name)
{
  return vm.count(name) && !vm[name].defaulted();
}

/** True when s ends with `end`. */
inline bool EndsWith(const std::string& s, const std::string& end)
{
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

/** Applies --ghost-pressure P (if given) to a free network; UsageError if impossible. */
void ApplyGhostPressure(const po::variables_map& vm, Mesh& mesh);

int GenerateCommand(int argc, char** argv);

/** Where the solver options are used: relax and generate --relax (every solver, a time limit),
 *  or simulate (Newton only). */
enum class SolverUse
{
  Relax,
  Simulate
};
/** The equilibrium solver the options chose, with its options. */
struct SolverChoice
{
  bool gaussSeidel = false; ///< the paper's Gauss-Seidel (paper), or else Newton (newton)
  NewtonOptions newton;
  GaussSeidelOptions paper;
};
/** The solver options (--solver, --gamma, tolerances, --max-iterations, --t-dist,
 *  --t1-schedule, --linear-solver, --jacobian, --max-memory, --max-seconds, --threads). */
void AddSolverOptions(po::options_description& opts, SolverUse use);
/** Reads and checks them (UsageError if impossible) and applies --threads. */
SolverChoice SolverOptionsFrom(const po::variables_map& vm, SolverUse use);
/**
 * Under an MPI launcher with more than one rank: the saddle point's systems divided between the
 * ranks by PETSc (auto becomes petsc; the Levenberg-Marquardt fallback too), every rank running
 * the same iteration; UsageError for what cannot run so (Gauss-Seidel, Levenberg-Marquardt as the
 * solver, other back-ends, --max-seconds). Nothing on one rank.
 */
void DistributeSolver(SolverChoice& solver, const std::string& command);
/** --threads N (in AddSolverOptions too) and its effect: omp_set_num_threads(N) when N > 0. */
void AddThreadsOption(po::options_description& opts);
void ApplyThreadsOption(const po::variables_map& vm);
/** Factor size limit in bytes for MIB mebibytes, or 80% of the physical memory for 0. */
double MaxFactorBytes(double mib);
EquilibriumReport Relax(Mesh& mesh, const SolverChoice& solver);
bool WriteRelaxed(const Mesh& mesh, const EquilibriumReport& r, double gamma,
  const std::string& path, std::string* error);
/**
 * A run started from a frame of a series (--resume, or -i FRAME): every run parameter the user
 * did not give (--gas, --kappa, --gamma, --dt, --t-dist, --t-area) is taken from the frame; with
 * --resume, one given differently is a UsageError.
 */
void AdoptRunParameters(
  const po::variables_map& vm, const RunParameters& frame, bool resume, CoarseningOptions& o);
int RelaxCommand(int argc, char** argv);
int SimulateCommand(int argc, char** argv);
int AnalyzeCommand(int argc, char** argv);
int RenderCommand(int argc, char** argv);
int ExportCommand(int argc, char** argv);
int CheckCommand(int argc, char** argv);

} // namespace app
} // namespace foam

#endif
