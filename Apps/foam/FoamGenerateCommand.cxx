// foam generate: an initial network, written as .vtp.
#include "FoamCommand.h"

#include "FoamGenerators.h"
#include "FoamTopology.h"
#include "FoamNetworkFile.h"
#include "FoamPolyData.h"

#include <vtkPolyData.h>
#include "FoamValidate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <sys/resource.h>

namespace foam
{
namespace app
{

namespace
{
long PeakMemoryMiB()
{
  struct rusage u;
  ::getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024; // kilobytes on Linux
}
}

int GenerateCommand(int argc, char** argv)
{
  po::options_description opts("Options");
  opts.add_options()
    ("output,o", po::value<std::string>()->value_name("FILE.vtp"), "the network to write (required)")
    ("kind", po::value<std::string>()->default_value("voronoi")->value_name("KIND"),
     "voronoi | honeycomb | double | triple | flower")
    ("boundary", po::value<std::string>()->default_value("free")->value_name("B"),
     "free (a cluster in the atmosphere, the ghost bubble) | periodic (a torus); with --from "
     "plain polygons: how to read them (default: periodic when every boundary edge repeats one "
     "period away, else free)")
    ("cells,n", po::value<long long>()->default_value(1000)->value_name("N"),
     "number of cells (voronoi, honeycomb); flower: sides + 1")
    ("seed,s", po::value<long long>()->default_value(1)->value_name("S"),
     "random seed (same seed, same bytes)")
    ("lloyd", po::value<int>()->default_value(0)->value_name("K"),
     "Lloyd iterations (voronoi): more ordered foams")
    ("polydispersity", po::value<double>()->default_value(0.0)->value_name("CV"),
     "coefficient of variation of log-normal factors on the target areas")
    ("ratio", po::value<double>()->default_value(1.0)->value_name("R"),
     "double bubble: area of the second cell over the first")
    ("sides", po::value<int>()->value_name("N"), "flower: sides of the central cell (default 5)")
    ("ghost-pressure", po::value<double>()->default_value(1.0)->value_name("P"),
     "pressure of the atmosphere (and initial pressure of the cells)")
    ("from", po::value<std::string>()->value_name("FILE.vtp"),
     "rebuild the network from a .vtp file (ours, or plain polygons from any program)")
    ("rescale", "with --from: scale lengths so that the mean cell area is 1")
    ("straighten", "with --from: straight films and equal pressures (the straight-film start of "
     "the network's topology; its target areas stay; the films of two-sided cells keep their "
     "arcs)")
    ("tile", po::value<std::string>()->value_name("NX,NY"),
     "with --from a periodic network: NX by NY copies side by side (an equilibrium stays one; "
     "large warm frames for benchmarks)")
    ("renumber", "with --from: number the cells along a Hilbert curve, and their junctions and "
     "films in the order the cells meet them, as the Voronoi generator does (the same network "
     "and BubbleIds; on large networks every pass of the solver walks memory nearly in order); "
     "last, after --tile and --polydispersity")
    ("relax", "bring the network to equilibrium before writing it (solver options below)")
    ("quiet,q", "print nothing on success");
  AddSolverOptions(opts, SolverUse::Relax);
  po::variables_map vm;
  if (!ParseOptions("generate", "-o FILE.vtp [OPTIONS]", opts, argc, argv, vm))
  {
    return 0;
  }
  if (!vm.count("output"))
  {
    throw UsageError{ "the option '--output' (-o FILE.vtp) is required" };
  }
  const std::string output = vm["output"].as<std::string>();
  if (output.size() < 5 || output.substr(output.size() - 4) != ".vtp")
  {
    throw UsageError{ "the output file must end in .vtp (got '" + output + "')" };
  }
  const auto t0 = std::chrono::steady_clock::now();
  Mesh mesh;
  std::string error;
  std::string what;
  if (vm.count("from"))
  {
    for (const char* o : { "kind", "cells", "seed", "lloyd", "ratio", "sides" })
    {
      if (Given(vm, o))
      {
        throw UsageError{ std::string("--from cannot be combined with --") + o };
      }
    }
    const std::string from = vm["from"].as<std::string>();
    vtkSmartPointer<vtkPolyData> pd = ReadPolyDataFile(from, &error);
    if (!pd)
    {
      throw UsageError{ error };
    }
    const bool ours = HasFoamNetwork(pd);
    if (ours && Given(vm, "ghost-pressure"))
    {
      throw UsageError{ "--ghost-pressure cannot change a network read from a FoamVTK file (it "
                        "carries its own pressures)" };
    }
    const double pg = vm["ghost-pressure"].as<double>();
    if (!std::isfinite(pg))
    {
      throw UsageError{ "--ghost-pressure must be finite" };
    }
    PlainImport how;
    if (Given(vm, "boundary"))
    {
      const std::string b = vm["boundary"].as<std::string>();
      if (ours)
      {
        throw UsageError{ "--boundary cannot change a network read from a FoamVTK file (it "
                          "carries its own boundary)" };
      }
      if (b != "free" && b != "periodic")
      {
        throw UsageError{ "unknown --boundary '" + b + "' (free or periodic)" };
      }
      how.boundary = b == "free" ? PlainBoundary::Free : PlainBoundary::Periodic;
    }
    const bool read = ours ? PolyDataToMesh(pd, mesh, &error)
                           : PlainPolyDataToMesh(pd, pg, mesh, &error, how);
    if (!read)
    {
      throw UsageError{ from + ": " + error };
    }
    if (!ours)
    {
      std::ostringstream said;
      said << "plain polygons read as ";
      if (mesh.IsPeriodic())
      {
        said << "a periodic tessellation of period " << mesh.lx << " x " << mesh.ly;
      }
      else
      {
        said << "a free cluster";
      }
      what = said.str() + (how.boundary == PlainBoundary::Auto ? " (as found)" : " (as asked)") +
        ", ";
    }
    if (vm.count("rescale"))
    {
      ScaleToUnitMeanArea(mesh);
    }
    if (vm.count("straighten"))
    {
      StraightenFilms(mesh);
      const ValidationReport straight = Validate(mesh);
      if (!straight.Ok())
      {
        throw UsageError{ "--straighten: with straight films the network is invalid: " +
          straight.Summary() };
      }
    }
    if (vm.count("tile"))
    {
      const std::string t = vm["tile"].as<std::string>();
      int nx = 0, ny = 0;
      char comma = 0, rest = 0;
      if (std::sscanf(t.c_str(), "%d%c%d%c", &nx, &comma, &ny, &rest) != 3 || comma != ',' ||
        nx < 1 || ny < 1 || nx > 10000 || ny > 10000)
      {
        throw UsageError{ "--tile takes two counts from 1 to 10000, e.g. --tile 10,10 (got '" + t + "')" };
      }
      Mesh tiled;
      if (!TilePeriodic(mesh, nx, ny, tiled, &error))
      {
        throw UsageError{ "--tile: " + error };
      }
      mesh = std::move(tiled);
    }
    const double cv = vm["polydispersity"].as<double>();
    if (!std::isfinite(cv) || cv < 0.0 || cv > 10.0)
    {
      throw UsageError{ "--polydispersity must be between 0 and 10" };
    }
    ApplyPolydispersity(mesh, cv, 1);
    if (vm.count("renumber"))
    {
      RenumberAlongHilbertCurve(mesh);
    }
    what += "from " + from;
  }
  else
  {
    if (vm.count("rescale") || vm.count("tile") || vm.count("straighten") || vm.count("renumber"))
    {
      throw UsageError{ "--rescale, --tile, --straighten and --renumber only apply with --from" };
    }
    GeneratorOptions g;
    if (!ParseNetworkKind(vm["kind"].as<std::string>(), g.kind))
    {
      throw UsageError{ "unknown --kind '" + vm["kind"].as<std::string>() +
        "' (voronoi, honeycomb, double, triple or flower)" };
    }
    const std::string b = vm["boundary"].as<std::string>();
    if (b == "free")
    {
      g.boundary = Boundary::Free;
    }
    else if (b == "periodic")
    {
      g.boundary = Boundary::Periodic;
    }
    else
    {
      throw UsageError{ "unknown --boundary '" + b + "' (free or periodic)" };
    }
    g.cells = vm["cells"].as<long long>();
    const long long seed = vm["seed"].as<long long>();
    if (seed < 0)
    {
      throw UsageError{ "--seed must not be negative" };
    }
    g.seed = static_cast<std::uint64_t>(seed);
    g.lloyd = vm["lloyd"].as<int>();
    g.polydispersity = vm["polydispersity"].as<double>();
    g.areaRatio = vm["ratio"].as<double>();
    g.ghostPressure = vm["ghost-pressure"].as<double>();
    g.gamma = vm["gamma"].as<double>();
    const bool exact = g.kind == NetworkKind::Double || g.kind == NetworkKind::Triple ||
      g.kind == NetworkKind::Flower;
    if (Given(vm, "ratio") && g.kind != NetworkKind::Double)
    {
      throw UsageError{ "--ratio applies to --kind double only" };
    }
    if (Given(vm, "sides") && g.kind != NetworkKind::Flower)
    {
      throw UsageError{ "--sides applies to --kind flower only" };
    }
    if (g.kind == NetworkKind::Flower)
    {
      if (vm.count("sides"))
      {
        g.sides = vm["sides"].as<int>();
        if (Given(vm, "cells") && g.cells != g.sides + 1LL)
        {
          throw UsageError{ "a flower of " + std::to_string(g.sides) + " sides has " +
            std::to_string(g.sides + 1) + " cells, not " + std::to_string(g.cells) };
        }
      }
      else if (Given(vm, "cells"))
      {
        if (g.cells < 4 || g.cells > 1001)
        {
          throw UsageError{ "a flower has between 4 and 1001 cells (got " +
            std::to_string(g.cells) + ")" };
        }
        g.sides = static_cast<int>(g.cells - 1);
      }
    }
    else if (exact && Given(vm, "cells"))
    {
      const long long want = g.kind == NetworkKind::Double ? 2 : 3;
      if (g.cells != want)
      {
        throw UsageError{ std::string("the ") + NetworkKindName(g.kind) + " bubble has " +
          std::to_string(want) + " cells, not " + std::to_string(g.cells) };
      }
    }
    if (!GenerateNetwork(g, mesh, &error))
    {
      throw UsageError{ error };
    }
    what = std::string(BoundaryName(g.boundary)) + " " + NetworkKindName(g.kind) +
      (g.kind == NetworkKind::Voronoi ? ", seed " + std::to_string(g.seed) : std::string());
  }
  const SolverChoice solver = SolverOptionsFrom(vm, SolverUse::Relax);
  EquilibriumReport relaxed;
  if (vm.count("relax"))
  {
    relaxed = Relax(mesh, solver);
  }
  const ValidationReport report = Validate(mesh);
  if (!report.Ok())
  {
    throw UsageError{ "the network is invalid: " + report.Summary() };
  }
  const auto t1 = std::chrono::steady_clock::now();
  const bool wrote = vm.count("relax") ? WriteRelaxed(mesh, relaxed, solver.newton.gamma, output, &error)
                                         : WriteNetworkFile(mesh, output, &error);
  if (!wrote)
  {
    throw UsageError{ error };
  }
  const double made = std::chrono::duration<double>(t1 - t0).count();
  const double written = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  if (!vm.count("quiet"))
  {
    std::cout << "wrote " << output << ": " << mesh.NumberOfCells() << " cells, "
              << mesh.NumberOfFilms() << " films, " << mesh.NumberOfJunctions() << " junctions ("
              << what << "); made in " << made << " s, written in " << written
              << " s, peak memory " << PeakMemoryMiB() << " MiB\n";
    if (vm.count("relax"))
    {
      std::cout << "relaxation: " << relaxed.ToString() << "\n";
    }
  }
  if (vm.count("relax") && !relaxed.converged)
  {
    std::cerr << "foam generate: not converged (the state reached is written): "
              << (relaxed.failure.empty() ? "iteration limit" : relaxed.failure) << "\n";
    return 3;
  }
  return 0;
}

} // namespace app
} // namespace foam
