// foam: generate, relax, simulate, analyse and render two-dimensional dry foams.
#include "FoamCommand.h"
#include "FoamLinearSolver.h"
#include "FoamMpi.h"
#include "FoamNetworkFile.h"
#include "FoamText.h"

#include <cstring>
#include <malloc.h>
#include <fstream>
#include <iostream>

namespace foam
{
namespace app
{

bool ParseOptions(const std::string& command, const std::string& synopsis,
  po::options_description& options, int argc, char** argv, po::variables_map& vm,
  const po::positional_options_description* positional)
{
  po::options_description common("General options");
  common.add_options()("help,h", "show this help and exit")(
    "config", po::value<std::string>()->value_name("FILE"),
    "read options from FILE (lines 'name = value'; the command line wins)");
  po::options_description all;
  all.add(options).add(common);
  try
  {
    po::command_line_parser parser(argc, argv);
    parser.options(all);
    if (positional)
    {
      parser.positional(*positional);
    }
    po::store(parser.run(), vm);
    if (vm.count("help"))
    {
      std::cout << "Usage: foam " << command << " " << synopsis << "\n\n" << all << "\n";
      return false;
    }
    if (vm.count("config"))
    {
      const std::string file = vm["config"].as<std::string>();
      std::ifstream in(file);
      if (!in)
      {
        throw UsageError{ "cannot read config file " + file };
      }
      po::store(po::parse_config_file(in, options, false), vm);
    }
    po::notify(vm);
  }
  catch (const po::error& e)
  {
    throw UsageError{ e.what() };
  }
  return true;
}

} // namespace app
} // namespace foam

namespace
{
void Usage(std::ostream& out)
{
  out << "Usage: foam COMMAND [OPTIONS]\n\n"
         "Simulates and analyses two-dimensional dry foam (quasi-static vertex model).\n\n"
         "Commands:\n"
         "  generate   make an initial foam network (random Voronoi, honeycomb, exact clusters)\n"
         "             or rebuild one from a polygon network (.vtp)\n"
         "  relax      bring a network to equilibrium (Plateau, Laplace-Young, target areas)\n"
         "  simulate   coarsen a foam in time (gas exchange, T1, T2, equilibrium) and write a\n"
         "             .vtp time series with a .pvd index for ParaView\n"
         "  analyze    statistics of a frame or a series: p(n), mu2, Aboav-Weaire, Lewis, von\n"
         "             Neumann, the scaling state; CSV tables, a summary and plots\n"
         "  render     pictures of a frame or a series (PNG and SVG; periodic foams as tiles)\n"
         "  export     a network as a Surface Evolver datafile (string model, arc mode)\n"
         "  check      whether networks and series (every frame) are valid\n\n"
         "Under mpirun: 'foam relax' and 'foam simulate' divide each system between the ranks\n"
         "(PETSc); 'foam simulate --seeds A-B' gives each rank its own seeds.\n\n"
         "Run 'foam COMMAND --help' for the options of a command.\n";
}
}

static int Run(int argc, char** argv)
{
  if (argc < 2)
  {
    Usage(std::cerr);
    return 2;
  }
  const std::string cmd = argv[1];
  foam::RemoveTemporaryFilesOnInterrupt();
#ifdef __GLIBC__
  // The solvers allocate and free blocks of tens of megabytes every iteration (MUMPS its fronts
  // and factor); glibc would map and unmap each and every page would fault anew (a third of a
  // warm 10,000-cell relaxation's factorizations): serve them all from the heap and keep it.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
#endif
  if (cmd == "--help" || cmd == "-h" || cmd == "help")
  {
    Usage(std::cout);
    return 0;
  }
  if (foam::app::mpi::Size() > 1 && cmd != "simulate" && cmd != "relax")
  {
    // Every rank would do the same work and write the same files.
    if (foam::app::mpi::Rank() == 0)
    {
      std::cerr << "foam " << cmd << ": error: under an MPI launcher with " << foam::app::mpi::Size()
                << " ranks only 'foam relax' and 'foam simulate' (one system over all ranks) and 'foam "
                   "simulate --seeds A-B' (one run per seed) divide their work; "
                   "run 'foam "
                << cmd << "' on one rank\n";
    }
    return 2;
  }
  try
  {
    if (cmd == "generate")
    {
      return foam::app::GenerateCommand(argc - 1, argv + 1);
    }
    if (cmd == "relax")
    {
      return foam::app::RelaxCommand(argc - 1, argv + 1);
    }
    if (cmd == "simulate")
    {
      return foam::app::SimulateCommand(argc - 1, argv + 1);
    }
    if (cmd == "analyze" || cmd == "analyse")
    {
      return foam::app::AnalyzeCommand(argc - 1, argv + 1);
    }
    if (cmd == "render")
    {
      return foam::app::RenderCommand(argc - 1, argv + 1);
    }
    if (cmd == "export")
    {
      return foam::app::ExportCommand(argc - 1, argv + 1);
    }
    if (cmd == "check")
    {
      return foam::app::CheckCommand(argc - 1, argv + 1);
    }
  }
  catch (const foam::app::UsageError& e)
  {
    // Under an MPI launcher every rank meets the same usage error: one says it.
    if (foam::app::mpi::Rank() == 0)
    {
      std::cerr << "foam " << cmd << ": error: " << foam::OneLine(e.message) << "\n";
    }
    return 2;
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << "foam " << cmd << ": error: out of memory\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "foam " << cmd << ": error: " << foam::OneLine(e.what()) << "\n";
    return 1;
  }
  std::cerr << "foam: error: unknown command '" << cmd << "' (try 'foam --help')\n";
  return 2;
}

int main(int argc, char** argv)
{
  foam::app::mpi::Start(&argc, &argv);
  const int code = Run(argc, argv);
  foam::StopPetsc(); // before MPI, which PETSc may have started
  foam::app::mpi::Stop();
  return code;
}
