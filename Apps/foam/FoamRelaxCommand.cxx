// foam relax: bring a network to the quasi-static equilibrium and write it with its report.
#include "FoamCommand.h"
#include "FoamMpi.h"

#include "FoamEquilibrium.h"
#include "FoamFrame.h"
#include "FoamNetworkFile.h"
#include "FoamNewton.h"
#include "FoamPolyData.h"
#include "FoamValidate.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPolyData.h>

#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <iostream>

namespace foam
{
namespace app
{

int RelaxCommand(int argc, char** argv)
{
  po::options_description opts("Options");
  opts.add_options()
    ("input,i", po::value<std::string>()->value_name("IN.vtp"), "the network to relax (or first argument)")
    ("output,o", po::value<std::string>()->value_name("OUT.vtp"), "the relaxed network (required)")
    ("ghost-pressure", po::value<double>()->value_name("P"),
     "set the atmosphere's pressure first (free networks)")
    ("quiet,q", "print nothing but errors");
  AddSolverOptions(opts, SolverUse::Relax);
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!ParseOptions("relax", "IN.vtp -o OUT.vtp [OPTIONS]", opts, argc, argv, vm, &positional))
  {
    return 0;
  }
  if (!vm.count("input"))
  {
    throw UsageError{ "no input network (foam relax IN.vtp -o OUT.vtp)" };
  }
  if (!vm.count("output"))
  {
    throw UsageError{ "the option '--output' (-o OUT.vtp) is required" };
  }
  const std::string output = vm["output"].as<std::string>();
  if (output.size() < 5 || output.substr(output.size() - 4) != ".vtp")
  {
    throw UsageError{ "the output file must end in .vtp (got '" + output + "')" };
  }
  SolverChoice solver = SolverOptionsFrom(vm, SolverUse::Relax);
  DistributeSolver(solver, "relax"); // under mpirun: one system over all ranks
  const bool writer = mpi::Rank() == 0;
  Mesh mesh;
  std::string error;
  if (!ReadNetworkFile(vm["input"].as<std::string>(), mesh, &error))
  {
    throw UsageError{ error };
  }
  ApplyGhostPressure(vm, mesh);
  const EquilibriumReport r = Relax(mesh, solver);
  const ValidationReport v = Validate(mesh);
  if (!v.Ok())
  {
    throw UsageError{ "the relaxation left an invalid network (not written): " + v.Summary() };
  }
  if (writer && !WriteRelaxed(mesh, r, solver.newton.gamma, output, &error))
  {
    throw UsageError{ error };
  }
  if (writer && !vm.count("quiet"))
  {
    std::cout << "wrote " << output << ": " << r.ToString() << "\n";
  }
  if (!r.converged)
  {
    if (writer)
    std::cerr << "foam relax: not converged (the state reached is written): "
              << (r.failure.empty() ? "iteration limit" : r.failure) << "\n";
    return 3;
  }
  return 0;
}

} // namespace app
} // namespace foam
