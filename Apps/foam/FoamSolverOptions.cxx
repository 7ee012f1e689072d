// The equilibrium solver options shared by foam relax, foam generate --relax and foam simulate.
#include "FoamCommand.h"
#include "FoamMpi.h"
#include "FoamLinearSolver.h"
#include "FoamText.h"

#include "FoamFrame.h"
#include "FoamNetworkFile.h"
#include "FoamPolyData.h"
#include "FoamText.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkPolyData.h>

#include <omp.h>
#include <unistd.h>

#include <cmath>

namespace foam
{
namespace app
{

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

void AddSolverOptions(po::options_description& opts, SolverUse use)
{
  const bool relax = use == SolverUse::Relax;
  opts.add_options()
    ("solver", po::value<std::string>()->default_value("newton")->value_name("S"),
     relax ? "newton (Newton on the saddle-point system of length at fixed areas, with T1 flips) | "
             "levenberg-marquardt (the earlier Newton: damped normal equations, the reference) | "
             "gauss-seidel (the paper's blocked Gauss-Seidel; slow, no T1) | "
             "gauss-seidel-coloured (the same blocks colour by colour, each colour in parallel)"
           : "newton (the saddle-point system) | levenberg-marquardt (the reference)")
    ("gamma", po::value<double>()->default_value(0.00025)->value_name("G"),
     "film tension (p_i - p_j = 2 gamma / r)")
    ("area-tolerance", po::value<double>()->default_value(1e-9)->value_name("T"),
     "largest relative area error of an equilibrium")
    ("angle-tolerance", po::value<double>()->default_value(1e-7)->value_name("T"),
     "largest angle error (radians) of an equilibrium")
    ("max-iterations", po::value<int>()->default_value(relax ? 400 : 100)->value_name("N"),
     relax ? "Newton iterations, or Gauss-Seidel sweeps x 100" : "Newton iterations per step")
    ("t-dist", po::value<double>()->default_value(0.05)->value_name("D"),
     relax ? "T1: films shorter than D flip during relaxation (0: none; Newton only)"
           : "T1: films shorter than D flip")
    ("t1-schedule", po::value<std::string>()->value_name("S"),
     "when due films flip: batch (converge, flip the due films, converge again; newton's default) | "
     "each-iteration (after every iteration; levenberg-marquardt's default)")
    ("flip-patch", po::value<int>()->default_value(2)->value_name("R"),
     "newton: the due films of a converged network flip in chunks, and the cells within R rings of "
     "a chunk's flips are relaxed first, the rest held (0: not; all in one batch)")
    ("linear-solver", po::value<std::string>()->default_value("auto")->value_name("L"),
     "Newton's factorization: auto (newton: Eigen's LDL^T for light factors, MUMPS for heavy ones "
     "and wherever pivoting is needed, as mumps-mixed where Eigen predicts a factor above 100 MB; "
     "iterative where the factor would exceed --max-memory; "
     "CHOLMOD for levenberg-marquardt) | mumps | "
     "cholmod | eigen | petsc (PETSc's solvers: by default its Cholesky with MUMPS; any KSP and "
     "PC through PETSC_OPTIONS with the prefix foam_, e.g. \"-foam_ksp_type gmres -foam_pc_type "
     "asm\") | mumps-mixed (MUMPS's factor in single precision: half its memory, faster; the "
     "solves refined in double; a negative curvature below 1e-6 of the diagonal goes unseen) | "
     "iterative (PETSc's GMRES with additive Schwarz, blocks of about 16,000 unknowns factorized "
     "by MUMPS, to Eisenstat-Walker's tolerance; no inertia: steps must curve upwards; far "
     "slower than a factorization where one fits)")
    ("jacobian", po::value<std::string>()->default_value("closed-form")->value_name("J"),
     "levenberg-marquardt's Jacobian: closed-form | differences (central differences, for "
     "comparison)")
    ("max-memory", po::value<double>()->default_value(0.0)->value_name("MIB"),
     "Newton: refuse systems whose factorization would need more (0: 80% of the memory); auto "
     "solves them iteratively instead where PETSc is built in")
    ("no-start-estimate", "newton: keep a start's equal pressures and its films (e.g. a "
     "straightened network) instead of estimating pressures and arcs from the cells' turning "
     "where they fit")
    ("no-fallback", "newton: when the saddle point fails, do not solve again with "
     "levenberg-marquardt (for benchmarks)")
    ("inertia-free-steps", "newton: far from the equilibrium, take a step whose factorization "
     "has a few negative eigenvalues too many where the step curves upwards, instead of growing "
     "the shift (faster on raw starts of 10^6 cells; not on small networks or in coarsening)");
  if (relax)
  {
    opts.add_options()(
      "max-seconds", po::value<double>()->default_value(0.0)->value_name("S"), "time limit (0: none)");
  }
  AddThreadsOption(opts);
}

SolverChoice SolverOptionsFrom(const po::variables_map& vm, SolverUse use)
{
  SolverChoice c;
  const std::string solver = vm["solver"].as<std::string>();
  const bool relax = use == SolverUse::Relax;
  NewtonMethod method = NewtonMethod::SaddlePoint;
  if (solver == "newton" || solver == "levenberg-marquardt")
  {
    method = solver == "newton" ? NewtonMethod::SaddlePoint : NewtonMethod::LevenbergMarquardt;
  }
  else if (relax && (solver == "gauss-seidel" || solver == "gauss-seidel-coloured"))
  {
    c.gaussSeidel = true;
    c.paper.coloured = solver == "gauss-seidel-coloured";
  }
  else
  {
    throw UsageError{ "unknown --solver '" + solver + (relax
        ? "' (newton, levenberg-marquardt, gauss-seidel or gauss-seidel-coloured)"
        : "' (newton or levenberg-marquardt)") };
  }
  ApplyThreadsOption(vm);
  NewtonOptions& o = c.newton;
  o = NewtonOptions::For(method);
  o.gamma = vm["gamma"].as<double>();
  o.areaTolerance = vm["area-tolerance"].as<double>();
  o.angleTolerance = vm["angle-tolerance"].as<double>();
  o.t1.distance = vm["t-dist"].as<double>();
  o.maxSeconds = relax ? vm["max-seconds"].as<double>() : 0.0;
  o.t1.patchRings = vm["flip-patch"].as<int>();
  if (o.t1.patchRings < 0 || o.t1.patchRings > 1000)
  {
    throw UsageError{ "--flip-patch must be between 0 and 1000 rings" };
  }
  if (vm.count("t1-schedule") && !ParseT1Schedule(vm["t1-schedule"].as<std::string>(), o.t1.schedule))
  {
    throw UsageError{ "unknown --t1-schedule '" + vm["t1-schedule"].as<std::string>() +
      "' (batch or each-iteration)" };
  }
  if (!ParseLinearBackend(vm["linear-solver"].as<std::string>(), o.linearSolver))
  {
    throw UsageError{ "unknown --linear-solver '" + vm["linear-solver"].as<std::string>() +
      "' (auto, mumps, cholmod, eigen, petsc, mumps-mixed or iterative)" };
  }
  if (!LinearBackendAvailable(o.linearSolver))
  {
    throw UsageError{ "--linear-solver " + vm["linear-solver"].as<std::string>() +
      " is not built into this foam" };
  }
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
  o.closedFormJacobian = jacobian == "closed-form";
  o.fallback = vm.count("no-fallback") == 0;
  o.inertiaFreeSteps = vm.count("inertia-free-steps") > 0;
  o.startEstimate = vm.count("no-start-estimate") == 0;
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
  if (!std::isfinite(o.t1.distance) || o.t1.distance < 0.0)
  {
    throw UsageError{ "--t-dist must not be negative" };
  }
  if (!std::isfinite(o.maxSeconds) || o.maxSeconds < 0.0)
  {
    throw UsageError{ "--max-seconds must not be negative" };
  }
  if (iterations < 1 || iterations > 1000000)
  {
    throw UsageError{ "--max-iterations must be between 1 and 1000000" };
  }
  o.maxIterations = iterations;
  static_cast<SolveOptions&>(c.paper) = o;
  c.paper.maxSweeps = 100 * iterations;
  return c;
}

EquilibriumReport Relax(Mesh& mesh, const SolverChoice& c)
{
  return c.gaussSeidel ? RelaxGaussSeidel(mesh, c.paper) : RelaxNewton(mesh, c.newton);
}

void AdoptRunParameters(
  const po::variables_map& vm, const RunParameters& p, bool resume, CoarseningOptions& o)
{
  // Each parameter the user did not give comes from the series; one given differently is an
  // error when resuming (the series would change its physics half way) and a branch otherwise.
  auto adopt = [&](const char* option, double& value, double fromFrame, const char* field) {
    if (!Given(vm, option))
    {
      value = fromFrame;
    }
    else if (resume && value != fromFrame)
    {
      throw UsageError{ Cat("--", option, " ", value, " differs from the series' ", fromFrame,
        " (", field, " of its last frame): a resumed run keeps the series' parameters; leave the "
        "option out, or start a new series from a frame with -i") };
    }
  };
  if (!Given(vm, "gas"))
  {
    o.gas.model = p.gas.model;
  }
  else if (resume && o.gas.model != p.gas.model)
  {
    throw UsageError{ std::string("--gas ") + o.gas.Name() + " differs from the series' " +
      p.gas.Name() + " (FoamGasModel of its last frame): a resumed run keeps the series' gas "
      "model; leave the option out, or start a new series from a frame with -i" };
  }
  adopt("kappa", o.gas.kappa, p.gas.kappa, "FoamKappa");
  adopt("gamma", o.newton.gamma, p.gamma, "FoamGamma");
  adopt("dt", o.dt, p.dt, "FoamDt");
  adopt("t-dist", o.newton.t1.distance, p.tDist, "FoamTDist");
  adopt("t-area", o.t2Area, p.tArea, "FoamTArea");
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

} // namespace app
} // namespace foam

namespace foam
{
namespace app
{
void DistributeSolver(SolverChoice& solver, const std::string& command)
{
  if (mpi::Size() <= 1)
  {
    return;
  }
  const std::string ranks = Cat(mpi::Size(), " ranks");
  if (solver.gaussSeidel || solver.newton.method != NewtonMethod::SaddlePoint)
  {
    throw UsageError{ "foam " + command + " on " + ranks +
      ": only the Newton solver's saddle point (--solver newton) divides its work" };
  }
  if (solver.newton.linearSolver == LinearBackend::Auto)
  {
    solver.newton.linearSolver = LinearBackend::Petsc;
  }
  if ((solver.newton.linearSolver != LinearBackend::Petsc &&
        solver.newton.linearSolver != LinearBackend::Iterative) || !PetscBuilt())
  {
    throw UsageError{ "foam " + command + " on " + ranks +
      ": the system is divided between the ranks by PETSc (--linear-solver petsc or iterative" +
      (PetscBuilt() ? ")" : ", not built into this foam)") };
  }
  if (solver.newton.maxSeconds > 0.0)
  {
    throw UsageError{ "foam " + command + " on " + ranks +
      ": no --max-seconds (the ranks' clocks would decide differently)" };
  }
  SetPetscDistributed(true);
}
} // namespace app
} // namespace foam
