// foam relax: bring a network to the quasi-static equilibrium and write it with its report.
#include "FoamCommand.h"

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

void AddSolverOptions(po::options_description& opts)
{
  opts.add_options()
    ("solver", po::value<std::string>()->default_value("newton")->value_name("S"),
     "newton (global Levenberg-Marquardt, with T1 flips) | gauss-seidel (the paper's blocked "
     "Gauss-Seidel; slow, no T1) | gauss-seidel-coloured (the same blocks colour by colour, "
     "each colour in parallel)")
    ("gamma", po::value<double>()->default_value(0.00025)->value_name("G"),
     "film tension (p_i - p_j = 2 gamma / r)")
    ("area-tolerance", po::value<double>()->default_value(1e-9)->value_name("T"),
     "largest relative area error at convergence")
    ("angle-tolerance", po::value<double>()->default_value(1e-7)->value_name("T"),
     "largest angle error (radians) at convergence")
    ("max-iterations", po::value<int>()->default_value(200)->value_name("N"),
     "Newton iterations, or Gauss-Seidel sweeps x 100")
    ("t1-distance", po::value<double>()->default_value(0.05)->value_name("D"),
     "films shorter than D flip during relaxation (0: none; Newton only)")
    ("max-seconds", po::value<double>()->default_value(0.0)->value_name("S"), "time limit (0: none)")
    ("jacobian", po::value<std::string>()->default_value("closed-form")->value_name("J"),
     "Newton's Jacobian: closed-form | differences (central differences, for comparison)");
  opts.add_options()
    ("max-memory", po::value<double>()->default_value(0.0)->value_name("MIB"),
     "Newton: refuse systems whose factorization would need more (0: 80% of the memory)");
  AddThreadsOption(opts);
}

double MaxFactorBytes(double mib)
{
  if (mib > 0.0)
  {
    return mib * 1048576.0;
  }
  const double pages = static_cast<double>(sysconf(_SC_PHYS_PAGES));
  const double size = static_cast<double>(sysconf(_SC_PAGESIZE));
  return pages > 0.0 && size > 0.0 ? 0.8 * pages * size : 0.0;
}

void AddThreadsOption(po::options_description& opts)
{
  opts.add_options()
    ("threads", po::value<int>()->default_value(0)->value_name("N"),
     "threads for the solvers (0: OpenMP's default, all cores or OMP_NUM_THREADS)");
}

void ApplyThreadsOption(const po::variables_map& vm)
{
  const int threads = vm["threads"].as<int>();
  if (threads < 0 || threads > 1024)
  {
    throw UsageError{ "--threads must be between 0 and 1024" };
  }
  if (threads > 0)
  {
    omp_set_num_threads(threads);
  }
}

bool SolverOptionsFrom(const po::variables_map& vm, EquilibriumOptions& o, bool& newton)
{
  const std::string solver = vm["solver"].as<std::string>();
  if (solver != "newton" && solver != "gauss-seidel" && solver != "gauss-seidel-coloured")
  {
    throw UsageError{ "unknown --solver '" + solver +
      "' (newton, gauss-seidel or gauss-seidel-coloured)" };
  }
  newton = solver == "newton";
  o.colouredSweeps = solver == "gauss-seidel-coloured";
  ApplyThreadsOption(vm);
  o.gamma = vm["gamma"].as<double>();
  o.areaTolerance = vm["area-tolerance"].as<double>();
  o.angleTolerance = vm["angle-tolerance"].as<double>();
  o.t1Distance = vm["t1-distance"].as<double>();
  o.maxSeconds = vm["max-seconds"].as<double>();
  const double mib = vm["max-memory"].as<double>();
  if (!std::isfinite(mib) || mib < 0.0)
  {
    throw UsageError{ "--max-memory must be a finite number of MiB, 0 or more" };
  }
  o.maxFactorBytes = MaxFactorBytes(mib);
  const std::string jacobian = vm["jacobian"].as<std::string>();
  if (jacobian != "closed-form" && jacobian != "differences")
  {
    throw UsageError{ "unknown --jacobian '" + jacobian + "' (closed-form or differences)" };
  }
  o.analyticJacobian = jacobian == "closed-form";
  const int iterations = vm["max-iterations"].as<int>();
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(o.gamma))
  {
    throw UsageError{ "--gamma must be positive and finite" };
  }
  if (!positive(o.areaTolerance) || !positive(o.angleTolerance))
  {
    throw UsageError{ "--area-tolerance and --angle-tolerance must be positive" };
  }
  if (!std::isfinite(o.t1Distance) || o.t1Distance < 0.0)
  {
    throw UsageError{ "--t1-distance must not be negative" };
  }
  if (!std::isfinite(o.maxSeconds) || o.maxSeconds < 0.0)
  {
    throw UsageError{ "--max-seconds must not be negative" };
  }
  if (iterations < 1 || iterations > 1000000)
  {
    throw UsageError{ "--max-iterations must be between 1 and 1000000" };
  }
  o.maxSweeps = newton ? iterations : 100 * iterations;
  return true;
}

void ApplyGhostPressure(const po::variables_map& vm, Mesh& mesh)
{
  if (vm.count("ghost-pressure"))
  {
    const double pg = vm["ghost-pressure"].as<double>();
    if (!std::isfinite(pg))
    {
      throw UsageError{ "--ghost-pressure must be finite" };
    }
    if (mesh.ghost == None)
    {
      throw UsageError{ "--ghost-pressure applies to free networks only (this one is periodic)" };
    }
    mesh.cells[mesh.ghost].pressure = pg;
  }
}

EquilibriumReport Relax(Mesh& mesh, const EquilibriumOptions& o, bool newton)
{
  return newton ? RelaxNewton(mesh, o, o.maxSweeps) : RelaxGaussSeidel(mesh, o);
}

/** The network with the report in its field data (FoamRelax* arrays). */
bool WriteRelaxed(const Mesh& mesh, const EquilibriumReport& r, double gamma,
  const std::string& path, std::string* error)
{
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(mesh);
  vtkNew<vtkDoubleArray> g;
  g->SetName("FoamGamma");
  g->InsertNextValue(gamma);
  pd->GetFieldData()->AddArray(g);
  AddReportFieldData(pd, r);
  return WritePolyDataFile(pd, path, error);
}

int RelaxCommand(int argc, char** argv)
{
  po::options_description opts("Options");
  opts.add_options()
    ("input,i", po::value<std::string>()->value_name("IN.vtp"), "the network to relax (or first argument)")
    ("output,o", po::value<std::string>()->value_name("OUT.vtp"), "the relaxed network (required)")
    ("ghost-pressure", po::value<double>()->value_name("P"),
     "set the atmosphere's pressure first (free networks)")
    ("quiet,q", "print nothing but errors");
  AddSolverOptions(opts);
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
  EquilibriumOptions o;
  bool newton = true;
  SolverOptionsFrom(vm, o, newton);
  Mesh mesh;
  std::string error;
  if (!ReadNetworkFile(vm["input"].as<std::string>(), mesh, &error))
  {
    throw UsageError{ error };
  }
  ApplyGhostPressure(vm, mesh);
  const EquilibriumReport r = Relax(mesh, o, newton);
  const ValidationReport v = Validate(mesh);
  if (!v.Ok())
  {
    throw UsageError{ "the relaxation left an invalid network (not written): " + v.Summary() };
  }
  if (!WriteRelaxed(mesh, r, o.gamma, output, &error))
  {
    throw UsageError{ error };
  }
  if (!vm.count("quiet"))
  {
    std::cout << "wrote " << output << ": " << r.ToString() << "\n";
  }
  if (!r.converged)
  {
    std::cerr << "foam relax: not converged (the state reached is written): "
              << (r.failure.empty() ? "iteration limit" : r.failure) << "\n";
    return 3;
  }
  return 0;
}

} // namespace app
} // namespace foam
