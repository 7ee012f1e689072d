// foam simulate: coarsen a foam in time and write a .vtp time series with a .pvd index.
#include "FoamCommand.h"

#include "FoamCoarseningRun.h"
#include "FoamFrame.h"
#include "FoamGenerators.h"
#include "FoamNetworkFile.h"
#include "FoamNewton.h"
#include "FoamPolyData.h"
#include "FoamText.h"
#include "FoamTimeSeries.h"
#include "FoamTopology.h"
#include "FoamValidate.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace foam
{
namespace app
{

namespace
{
std::string Duration(double s)
{
  if (!std::isfinite(s) || s < 0)
  {
    return "?";
  }
  char buf[64];
  if (s < 120)
  {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  }
  else if (s < 7200)
  {
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  }
  else
  {
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  }
  return buf;
}
} // namespace

int SimulateCommand(int argc, char** argv)
{
  po::options_description opts("Options");
  opts.add_options()
    ("output,o", po::value<std::string>()->default_value("output")->value_name("DIR"),
     "folder of the series (NAME_000000.vtp ... and NAME.pvd)")
    ("name", po::value<std::string>()->default_value("foam")->value_name("NAME"), "series name")
    ("input,i", po::value<std::string>()->value_name("IN.vtp"),
     "start from this network (ours, e.g. any saved frame, or plain polygons) instead of a random one")
    ("resume", "continue the series in DIR from its last frame")
    ("cells,n", po::value<long long>()->default_value(1000)->value_name("N"), "random start: cells")
    ("boundary", po::value<std::string>()->default_value("free")->value_name("B"),
     "random start: free | periodic")
    ("seed,s", po::value<long long>()->default_value(1)->value_name("S"), "random start: seed")
    ("lloyd", po::value<int>()->default_value(0)->value_name("K"), "random start: Lloyd iterations")
    ("polydispersity", po::value<double>()->default_value(0.0)->value_name("CV"),
     "random start: spread of the target areas")
    ("gas", po::value<std::string>()->default_value("imposed")->value_name("MODEL"),
     "imposed (the paper's eq. 14, von Neumann's law on the target areas) | diffusion (flux "
     "through each film from the pressure difference and the arc length) | none (target areas "
     "stay; with --collapse)")
    ("collapse", po::value<std::string>()->value_name("IDS"),
     "comma-separated BubbleIds to collapse in the first step (T1 flips of their shortest films, "
     "then T2: the paper's Figure 7)")
    ("kappa", po::value<double>()->default_value(100.0)->value_name("K"), "diffusion constant")
    ("dt", po::value<double>()->default_value(1.0)->value_name("DT"), "time step")
    ("t-area", po::value<double>()->default_value(0.05)->value_name("A"),
     "T2: two- and three-sided cells with target area at most A vanish")
    ("ghost-pressure", po::value<double>()->value_name("P"), "pressure of the atmosphere (free)")
    ("steps", po::value<int>()->default_value(0)->value_name("N"),
     "stop after step N (0: run until two cells are left, or three on a torus)")
    ("until-cells", po::value<int>()->default_value(0)->value_name("N"),
     "stop after the step that leaves at most N cells, that step written (0: no such limit)")
    ("every", po::value<int>()->default_value(1)->value_name("K"), "write every K-th step")
    ("max-seconds", po::value<double>()->default_value(0.0)->value_name("S"),
     "stop after the step during which S seconds have passed, that step written (0: no limit; "
     "continue later with --resume)")
    ("no-films", "write the frames without their films files (NAME_films_000123.vtp: about as "
     "large as the frames)")
    ("quiet,q", "no progress line and no summary");
  AddSolverOptions(opts, SolverUse::Simulate);
  po::variables_map vm;
  if (!ParseOptions("simulate", "[-o DIR] [OPTIONS]", opts, argc, argv, vm))
  {
    return 0;
  }
  CoarseningOptions o;
  o.newton = SolverOptionsFrom(vm, SolverUse::Simulate).newton;
  if (!ParseGasModel(vm["gas"].as<std::string>(), o.gas.model))
  {
    throw UsageError{ "unknown --gas '" + vm["gas"].as<std::string>() + "' (imposed, diffusion or none)" };
  }
  o.gas.kappa = vm["kappa"].as<double>();
  o.dt = vm["dt"].as<double>();
  o.t2Area = vm["t-area"].as<double>();
  std::vector<std::int64_t> collapse;
  if (vm.count("collapse"))
  {
    std::stringstream list(vm["collapse"].as<std::string>());
    for (std::string item; std::getline(list, item, ',');)
    {
      std::size_t used = 0;
      long long id = -1;
      try
      {
        id = std::stoll(item, &used);
      }
      catch (const std::exception&)
      {
        used = 0;
      }
      if (used != item.size() || id < 0)
      {
        throw UsageError{ "--collapse takes BubbleIds separated by commas (got '" + item + "')" };
      }
      collapse.push_back(id);
    }
  }
  const int maxSteps = vm["steps"].as<int>();
  const int every = vm["every"].as<int>();
  if (maxSteps < 0)
  {
    throw UsageError{ "--steps must not be negative" };
  }
  if (every < 1)
  {
    throw UsageError{ "--every must be at least 1" };
  }
  const bool films = !vm.count("no-films");
  const int untilCells = vm["until-cells"].as<int>();
  if (untilCells < 0)
  {
    throw UsageError{ "--until-cells must not be negative" };
  }
  const double maxSeconds = vm["max-seconds"].as<double>();
  if (!std::isfinite(maxSeconds) || maxSeconds < 0.0)
  {
    throw UsageError{ "--max-seconds must be a non-negative number of seconds" };
  }
  if (o.gas.model == GasModel::NoExchange && maxSteps == 0)
  {
    throw UsageError{ "--gas none changes nothing by itself: give --steps N" };
  }
  const bool resume = vm.count("resume") > 0;
  if (resume && vm.count("input"))
  {
    throw UsageError{ "--resume continues the series in DIR; it takes no --input" };
  }
  const bool quiet = vm.count("quiet") > 0;

  // The start: the last frame (resume), a file, or a random foam.
  Mesh mesh;
  std::string error;
  int step = 0;
  double time = 0.0;
  TimeSeriesWriter series;
  const std::string dir = vm["output"].as<std::string>();
  const std::string name = vm["name"].as<std::string>();
  std::string startFile;
  if (resume)
  {
    std::vector<TimeSeriesWriter::Frame> frames;
    if (!TimeSeriesWriter::ReadIndex(dir + "/" + name + ".pvd", frames, &error))
    {
      throw UsageError{ "cannot resume: " + error };
    }
    if (frames.empty())
    {
      throw UsageError{ "cannot resume: " + dir + "/" + name + ".pvd lists no frame" };
    }
    startFile = dir + "/" + frames.back().file;
  }
  else if (vm.count("input"))
  {
    startFile = vm["input"].as<std::string>();
  }
  long long t1Total = 0, t2Total = 0;
  if (!startFile.empty())
  {
    vtkSmartPointer<vtkPolyData> pd = ReadPolyDataFile(startFile, &error);
    if (!pd || !PolyDataToMesh(pd, mesh, &error))
    {
      throw UsageError{ error };
    }
    const RunParameters p = ReadRunParameters(pd);
    step = p.step;
    time = p.time;
    t1Total = p.t1Total;
    t2Total = p.t2Total;
    if (p.present)
    {
      AdoptRunParameters(vm, p, resume, o);
    }
  }
  else
  {
    GeneratorOptions g;
    g.cells = vm["cells"].as<long long>();
    g.seed = static_cast<std::uint64_t>(vm["seed"].as<long long>());
    g.lloyd = vm["lloyd"].as<int>();
    g.polydispersity = vm["polydispersity"].as<double>();
    const std::string b = vm["boundary"].as<std::string>();
    if (b != "free" && b != "periodic")
    {
      throw UsageError{ "unknown --boundary '" + b + "' (free or periodic)" };
    }
    g.boundary = b == "free" ? Boundary::Free : Boundary::Periodic;
    if (!CheckGeneratorOptions(g, &error) || !GenerateNetwork(g, mesh, &error))
    {
      throw UsageError{ error };
    }
  }
  const std::string why = CheckCoarseningOptions(o);
  if (!why.empty())
  {
    throw UsageError{ why };
  }
  ApplyGhostPressure(vm, mesh);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const Index startCells = mesh.NumberOfCells();
  CoarseningRun run(o);
  if (!run.Start(std::move(mesh), step, time, t1Total, t2Total, &error))
  {
    throw UsageError{ error };
  }
  for (std::int64_t id : collapse)
  {
    if (FindCell(run.State(), id) == None)
    {
      throw UsageError{ Cat("--collapse: there is no cell with BubbleId ", id) };
    }
  }
  run.CollapseNext(collapse);
  // Only now, with a start that is an equilibrium, does anything go to disk.
  if (!series.Open(dir, name, resume, &error))
  {
    throw UsageError{ error };
  }
  if (resume && !series.TruncateAfter(step, &error))
  {
    throw UsageError{ error };
  }
  auto write = [&]() {
    if (!series.WriteFrame(FramePolyData(run.State(), o, InfoOf(run)), run.Step(), run.Time(), &error,
          films ? FilmsPolyData(run.State()) : nullptr))
    {
      throw UsageError{ error };
    }
  };
  if (!resume)
  {
    write();
  }
  int status = 0;
  const int firstStep = step;
  double stepSeconds = 0.0;
  int written = step; // the step of the last frame on disk
  bool outOfTime = false;
  while (!run.Ended() && (maxSteps == 0 || run.Step() < maxSteps) && !outOfTime)
  {
    const Index before = run.State().NumberOfCells();
    const CoarseningRun::Status result = run.Advance();
    if (result == CoarseningRun::Status::Ended)
    {
      // Nothing new (the model cannot coarsen further): the last equilibrium is the last frame.
      if (written != run.Step())
      {
        write();
      }
      break;
    }
    if (run.InvalidState())
    {
      // The invalid network is not written; the last valid state is the last frame.
      if (written != run.Step())
      {
        write();
        written = run.Step();
      }
      std::cerr << (quiet ? "" : "\n") << "foam simulate: " << run.Why()
                << " (not written; the last valid state is the last frame)\n";
      status = 3;
      break;
    }
    const int now = run.Step();
    stepSeconds = elapsed() / (now - firstStep);
    const bool failed = result == CoarseningRun::Status::Failed;
    outOfTime = maxSeconds > 0.0 && elapsed() >= maxSeconds;
    const bool fewEnough = untilCells > 0 && run.State().NumberOfCells() <= untilCells;
    if (now % every == 0 || failed || run.Ended() || (maxSteps > 0 && now >= maxSteps) || outOfTime ||
      fewEnough)
    {
      write();
      written = now;
    }
    if (!quiet)
    {
      const StepReport& last = run.LastReport();
      const Index cells = run.State().NumberOfCells();
      // Steps left: from --steps, or from the rate at which cells go.
      double left = NAN;
      if (maxSteps > 0)
      {
        left = (maxSteps - now) * stepSeconds;
      }
      else if (cells < startCells)
      {
        const double gone = double(startCells - cells) / (now - firstStep);
        left = (cells - 2) / gone * stepSeconds * 0.5; // later steps are smaller
      }
      std::cerr << "\rstep " << now << ": " << cells << " cells (" << (before - cells)
                << " gone), T1 " << last.T1() << ", T2 " << last.T2() << ", area error "
                << last.equilibrium.maxAreaError << ", angle error " << last.equilibrium.maxAngleError
                << " deg, " << last.equilibrium.sweeps << " it, " << stepSeconds
                << " s/step, left ~" << Duration(left) << "      " << std::flush;
    }
    if (failed)
    {
      std::cerr << (quiet ? "" : "\n") << "foam simulate: " << run.Why()
                << " (its state is the last frame)\n";
      status = 3;
      break;
    }
    if (fewEnough)
    {
      break;
    }
  }
  const std::string ended = run.Ended() && status == 0 ? run.Why() : std::string();
  step = run.Step();
  if (!quiet)
  {
    std::cerr << "\n";
    std::cout << "simulated steps " << firstStep << " to " << step << " in " << Duration(elapsed())
              << ": " << startCells << " -> " << run.State().NumberOfCells() << " cells, "
              << run.TotalT1() << " T1 and " << run.TotalT2() << " T2 events; "
              << (status == 3 ? Cat("stopped: step ", step, " did not reach equilibrium")
                              : (!ended.empty() ? ended
                                : (outOfTime && !run.Ended()
                                    ? Cat("stopped at the time limit of ", maxSeconds,
                                        " s (continue with --resume)")
                                    : std::string("stopped at the step limit"))))
              << ".\n"
              << "wrote " << series.Frames().size() << " frames and " << series.IndexPath()
              << " (open the .pvd in ParaView: File > Open, Apply, then play)\n";
  }
  return status;
}

} // namespace app
} // namespace foam
