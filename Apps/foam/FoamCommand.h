/**
 * @file FoamCommand.h
 * @brief Shared plumbing of the foam subcommands: options from the command line and a config file.
 */
#ifndef FoamCommand_h
#define FoamCommand_h

#include "FoamEquilibrium.h"
#include "FoamMesh.h"

#include <boost/program_options.hpp>

#include <string>

namespace foam
{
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
/** The solver options shared by relax and generate --relax, and their use. */
void AddSolverOptions(po::options_description& opts);
/** --threads N (in AddSolverOptions too) and its effect: omp_set_num_threads(N) when N > 0. */
void AddThreadsOption(po::options_description& opts);
void ApplyThreadsOption(const po::variables_map& vm);
/** Factor size limit in bytes for MIB mebibytes, or 80% of the physical memory for 0. */
double MaxFactorBytes(double mib);
bool SolverOptionsFrom(const po::variables_map& vm, EquilibriumOptions& o, bool& newton);
EquilibriumReport Relax(Mesh& mesh, const EquilibriumOptions& o, bool newton);
bool WriteRelaxed(const Mesh& mesh, const EquilibriumReport& r, double gamma,
  const std::string& path, std::string* error);
int RelaxCommand(int argc, char** argv);
int SimulateCommand(int argc, char** argv);
int AnalyzeCommand(int argc, char** argv);
int RenderCommand(int argc, char** argv);

} // namespace app
} // namespace foam

#endif
