// foam simulate: coarsen a foam in time and write a .vtp time series with a .pvd index.
#include "FoamCommand.h"
#include "FoamMpi.h"

#include "FoamCoarseningRun.h"
#include "FoamFrame.h"
#include "FoamGenerators.h"
#include "FoamMemory.h"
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

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <fcntl.h>
#include <omp.h>
#include <sys/file.h>
#include <unistd.h>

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

/** What one run is to do (the options that are the same for every run of an ensemble). */
struct RunSpec
{
  CoarseningOptions options;
  std::vector<std::int64_t> collapse;
  int maxSteps = 0, every = 1, untilCells = 0;
  double maxSeconds = 0.0;
  bool films = true, resume = false, quiet = false;
  /** Several ranks solve this one run together (DistributeSolver): rank 0 writes and prints,
   *  and every rank learns whether its writes worked. */
  bool distributed = false;
  std::string dir, name;
  long long seed = 1;
};

/** How a run went (for the ensemble's table). */
struct RunOutcome
{
  int status = 0;
  int firstStep = 0, lastStep = 0;
  long long startCells = 0, endCells = 0, t1 = 0, t2 = 0;
  double seconds = 0.0;
  std::string why; ///< how it ended
};

RunOutcome SimulateOne(const po::variables_map& vm, const RunSpec& spec)
{
  CoarseningOptions o = spec.options;
  const std::vector<std::int64_t>& collapse = spec.collapse;
  const int maxSteps = spec.maxSteps, every = spec.every, untilCells = spec.untilCells;
  const double maxSeconds = spec.maxSeconds;
  const bool writer = !spec.distributed || mpi::Rank() == 0;
  const bool films = spec.films, resume = spec.resume, quiet = spec.quiet || !writer;
  auto agree = [&](bool ok) { return spec.distributed ? mpi::AllTrue(ok) : ok; };
  // The start: the last frame (resume), a file, or a random foam.
  Mesh mesh;
  std::string error;
  int step = 0;
  double time = 0.0;
  TimeSeriesWriter series;
  const std::string& dir = spec.dir;
  const std::string& name = spec.name;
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
  CoarseningRun::Totals totals;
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
    totals = p.totals;
    if (p.present)
    {
      AdoptRunParameters(vm, p, resume, o);
    }
  }
  else
  {
    GeneratorOptions g;
    g.cells = vm["cells"].as<long long>();
    g.seed = static_cast<std::uint64_t>(spec.seed);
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
  ReturnFreeMemory(); // what reading the start used (FoamMemory.h)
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
  if (!run.Start(std::move(mesh), step, time, totals, &error))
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
  const bool opened =
    !writer || (series.Open(dir, name, resume, &error) && (!resume || series.TruncateAfter(step, &error)));
  if (!agree(opened))
  {
    throw UsageError{ writer ? error : std::string("rank 0 could not open the series") };
  }
  // A frame is written in the background while the next step is solved: at 10,000 cells the
  // frame and its films (arcs sampled, polygons triangulated, zlib) took a fifth of a coarsening
  // step. One frame at a time, from a copy of the state; the next frame and the end of the run
  // wait for it, and a frame that could not be written stops the run there (its error). The index
  // lists a frame only once it is complete, as before.
  std::future<std::string> writing; // the frame in flight: "" when it was written, else why not
  auto finishWriting = [&]() {
    const std::string failure = writing.valid() ? writing.get() : std::string();
    if (!agree(failure.empty()))
    {
      throw UsageError{ writer ? failure : std::string("rank 0 could not write a frame") };
    }
  };
  auto write = [&]() {
    finishWriting();
    if (writer)
    {
      // WriteFrame is one unit for the interrupt handlers: a signal waits for the frame in
      // flight, which is then complete and listed.
      writing = std::async(std::launch::async,
        [&series, o, films, state = run.State(), info = InfoOf(run), at = run.Step(),
          time = run.Time()]() {
          std::string failure;
          const bool ok = series.WriteFrame(FramePolyData(state, o, info), at, time, &failure,
            films ? FilmsPolyData(state) : nullptr);
          return ok ? std::string()
                    : (failure.empty() ? std::string("a frame could not be written") : failure);
        });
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
    const double stepStart = elapsed();
    const CoarseningRun::Status result = run.Advance();
    const double thisStep = elapsed() - stepStart;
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
      if (writer)
      {
        std::cerr << (quiet ? "" : "\n") << "foam simulate: " << run.Why()
                  << " (not written; the last valid state is the last frame)\n";
      }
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
                << " deg, " << last.equilibrium.sweeps << " it"
                << (last.parts > 1 ? Cat(" (in ", last.parts, " parts of dt)") : std::string())
                << ", " << thisStep << " s (" << stepSeconds
                << " s/step since the start), left ~" << Duration(left) << "      " << std::flush;
    }
    if (failed)
    {
      if (writer)
      {
        std::cerr << (quiet ? "" : "\n") << "foam simulate: " << run.Why()
                  << " (its state is the last frame)\n";
      }
      status = 3;
      break;
    }
    if (fewEnough)
    {
      break;
    }
  }
  finishWriting();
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
  RunOutcome outcome;
  outcome.status = status;
  outcome.firstStep = firstStep;
  outcome.lastStep = step;
  outcome.startCells = startCells;
  outcome.endCells = run.State().NumberOfCells();
  outcome.t1 = run.TotalT1();
  outcome.t2 = run.TotalT2();
  outcome.seconds = elapsed();
  outcome.why = status == 3 ? Cat("step ", step, " did not reach equilibrium")
                            : (!ended.empty() ? ended
                                : (outOfTime && !run.Ended() ? std::string("time limit")
                                    : (untilCells > 0 && outcome.endCells <= untilCells
                                        ? std::string("cell limit") : std::string("step limit"))));
  return outcome;
}

/** A whole non-negative integer in std::stoll's syntax; false otherwise. */
bool ParseNonNegative(const std::string& item, long long& v)
{
  std::size_t used = 0;
  try
  {
    v = std::stoll(item, &used);
  }
  catch (const std::exception&)
  {
    return false;
  }
  return used == item.size() && v >= 0;
}

/** Parses --seeds: A-B ranges and single seeds separated by commas (non-negative, distinct). */
std::vector<long long> ParseSeeds(const std::string& text)
{
  std::vector<long long> seeds;
  std::stringstream list(text);
  auto number = [&](const std::string& item) {
    long long v = -1;
    if (item.empty() || !std::isdigit(static_cast<unsigned char>(item[0])) || !ParseNonNegative(item, v))
    {
      throw UsageError{ "--seeds takes non-negative seeds and ranges A-B separated by commas "
                        "(got '" + text + "')" };
    }
    return v;
  };
  for (std::string item; std::getline(list, item, ',');)
  {
    const std::size_t dash = item.find('-', 1);
    const long long a = number(dash == std::string::npos ? item : item.substr(0, dash));
    const long long b = dash == std::string::npos ? a : number(item.substr(dash + 1));
    if (b < a || b - a >= 1000000 || seeds.size() + (b - a) >= 1000000)
    {
      throw UsageError{ "--seeds: a range A-B needs A <= B and at most a million seeds (got '" + item + "')" };
    }
    for (long long v = a; v <= b; ++v)
    {
      seeds.push_back(v);
    }
  }
  std::vector<long long> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (seeds.empty() || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
  {
    throw UsageError{ "--seeds: give each seed once (got '" + text + "')" };
  }
  return seeds;
}

std::string CsvField(const std::string& text)
{
  if (text.find_first_of(",\"\n") == std::string::npos)
  {
    return text;
  }
  std::string q = "\"";
  for (char c : text)
  {
    q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  }
  return q + "\"";
}

const char* const RunHeader =
  "seed,rank,status,first_step,last_step,start_cells,end_cells,t1,t2,seconds,ended\n";

/** The folder of a seed's run in an ensemble. */
std::string SeedFolder(const std::string& root, long long seed)
{
  return root + "/seed-" + std::to_string(seed);
}

/**
 * Rebuilds the ensemble's index from the run records in its folders: DIR/runs.csv (every
 * record, by seed) and DIR/runs.txt (the series of the runs that wrote one). Under an exclusive
 * lock on DIR/.runs.lock, so that separate processes finishing at once (a job array) each list
 * every run finished before they took the lock: the last one lists all.
 */
bool WriteEnsembleIndex(const std::string& root, const std::string& name, std::string* error)
{
  namespace fs = std::filesystem;
  const std::string lockPath = root + "/.runs.lock";
  const int fd = ::open(lockPath.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || ::flock(fd, LOCK_EX) != 0)
  {
    if (fd >= 0)
    {
      ::close(fd);
    }
    *error = "cannot lock " + lockPath;
    return false;
  }
  std::vector<std::pair<long long, std::string>> runs; // seed, folder name
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(root, ec))
  {
    const std::string folder = entry.path().filename().string();
    if (folder.rfind("seed-", 0) != 0 || !entry.is_directory(ec))
    {
      continue;
    }
    const std::string digits = folder.substr(5);
    if (digits.empty() || digits.size() > 18 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    {
      continue;
    }
    if (fs::exists(entry.path() / "run.csv", ec))
    {
      runs.emplace_back(std::stoll(digits), folder);
    }
  }
  std::sort(runs.begin(), runs.end());
  std::string table = RunHeader, manifest;
  for (const auto& run : runs)
  {
    std::ifstream in(root + "/" + run.second + "/run.csv");
    std::string line;
    std::getline(in, line); // header
    if (std::getline(in, line) && !line.empty())
    {
      table += line + "\n";
    }
    std::vector<TimeSeriesWriter::Frame> frames;
    std::string ignored;
    if (TimeSeriesWriter::ReadIndex(root + "/" + run.second + "/" + name + ".pvd", frames, &ignored) &&
      !frames.empty())
    {
      manifest += run.second + "/" + name + ".pvd\n";
    }
  }
  const bool ok = WriteTextFile(root + "/runs.csv", table, error) &&
    WriteTextFile(root + "/runs.txt", manifest, error);
  ::flock(fd, LOCK_UN);
  ::close(fd);
  return ok;
}

int SimulateEnsemble(const po::variables_map& vm, const RunSpec& spec, const std::vector<long long>& seeds)
{
  const std::string& root = spec.dir;
  std::string error;
  const int rank = mpi::Rank(), ranks = mpi::Size();
  // Ranks sharing a machine share its cores (unless told otherwise).
  if (mpi::LocalSize() > 1 && !Given(vm, "threads") && std::getenv("OMP_NUM_THREADS") == nullptr)
  {
    omp_set_num_threads(std::max(1, omp_get_num_procs() / mpi::LocalSize()));
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<long long> mine; // seed, status
  // Any rank may fail to make the folder; each says so for its seeds and goes on to the end,
  // so that every rank reaches the collective step below.
  const bool folder = MakeFolders(root, &error);
  for (std::size_t i = static_cast<std::size_t>(rank); i < seeds.size(); i += ranks)
  {
    RunSpec one = spec;
    one.seed = seeds[i];
    one.dir = SeedFolder(root, seeds[i]);
    std::error_code ec;
    one.resume = spec.resume && std::filesystem::exists(one.dir + "/" + spec.name + ".pvd", ec);
    one.quiet = true;
    RunOutcome out;
    std::string message;
    try
    {
      if (!folder)
      {
        throw UsageError{ error };
      }
      out = SimulateOne(vm, one);
    }
    catch (const UsageError& e)
    {
      out.status = 2;
      message = e.message;
    }
    catch (const std::bad_alloc&)
    {
      out.status = 1;
      message = "out of memory";
    }
    catch (const std::exception& e)
    {
      out.status = 1;
      message = e.what();
    }
    const std::string ended = message.empty() ? out.why : OneLine(message);
    std::string recordError;
    if (folder && MakeFolders(one.dir, &recordError))
    {
      std::ostringstream row;
      row.precision(4);
      row << std::fixed;
      row << RunHeader << one.seed << "," << rank << "," << out.status << "," << out.firstStep << ","
          << out.lastStep << "," << out.startCells << "," << out.endCells << "," << out.t1 << ","
          << out.t2 << "," << out.seconds << "," << CsvField(ended) << "\n";
      WriteTextFile(one.dir + "/run.csv", row.str(), &recordError);
    }
    if (!recordError.empty() && message.empty())
    {
      message = recordError;
      out.status = std::max(out.status, 1);
    }
    if (!message.empty())
    {
      std::cerr << "foam simulate: seed " << one.seed << ": error: " << OneLine(message) << "\n";
    }
    else if (!spec.quiet)
    {
      std::cout << "seed " << one.seed << " (rank " << rank << "): steps " << out.firstStep << " to "
                << out.lastStep << ", " << out.startCells << " -> " << out.endCells << " cells, "
                << out.t1 << " T1, " << out.t2 << " T2 in " << Duration(out.seconds) << "; "
                << out.why << "\n"
                << std::flush;
    }
    mine.push_back(one.seed);
    mine.push_back(out.status);
  }
  const std::vector<long long> all = mpi::AllGather(mine);
  int worst = 0, failed = 0;
  for (std::size_t i = 1; i < all.size(); i += 2)
  {
    worst = std::max<int>(worst, static_cast<int>(all[i]));
    failed += all[i] != 0;
  }
  if (rank == 0)
  {
    if (!folder || !WriteEnsembleIndex(root, spec.name, &error))
    {
      std::cerr << "foam simulate: error: " << OneLine(error) << "\n";
      return 2;
    }
    if (!spec.quiet)
    {
      const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << "ensemble of " << seeds.size() << " runs on " << ranks << (ranks == 1 ? " rank" : " ranks")
                << " in " << Duration(seconds) << ": " << seeds.size() - failed << " ran to their end, "
                << failed << " failed; " << root << "/runs.txt lists the series (foam analyze "
                << "--manifest " << root << "/runs.txt), " << root << "/runs.csv how each run went\n";
    }
  }
  return worst;
}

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
    ("seeds", po::value<std::string>()->value_name("LIST"),
     "an ensemble: one random start per seed (A-B, or A,B,C, or both), each run in "
     "DIR/seed-S; DIR/runs.txt lists the series (foam analyze --manifest DIR/runs.txt) and "
     "DIR/runs.csv how each run went. Under mpirun the ranks take the seeds in turn; the same "
     "folders come from separate runs with --seeds S each (a Slurm job array, GNU parallel)")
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
  SolverChoice choice = SolverOptionsFrom(vm, SolverUse::Simulate);
  const bool distributed = mpi::Size() > 1 && !vm.count("seeds");
  if (distributed)
  {
    DistributeSolver(choice, "simulate"); // one run, its systems over all ranks
    if (vm["max-seconds"].as<double>() > 0.0)
    {
      throw UsageError{ "foam simulate on several ranks: no --max-seconds (the ranks' clocks "
                        "would decide differently)" };
    }
  }
  o.newton = choice.newton;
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
      long long id = -1;
      if (!ParseNonNegative(item, id))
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

  RunSpec spec;
  spec.options = o;
  spec.collapse = collapse;
  spec.maxSteps = maxSteps;
  spec.every = every;
  spec.untilCells = untilCells;
  spec.maxSeconds = maxSeconds;
  spec.films = films;
  spec.resume = resume;
  spec.quiet = quiet;
  spec.dir = vm["output"].as<std::string>();
  spec.name = vm["name"].as<std::string>();
  spec.seed = vm["seed"].as<long long>();
  if (!vm.count("seeds"))
  {
    spec.distributed = distributed;
    return SimulateOne(vm, spec).status;
  }
  if (Given(vm, "seed"))
  {
    throw UsageError{ "give --seed S (one run in DIR) or --seeds A-B (one run per seed in "
                      "DIR/seed-S), not both" };
  }
  if (vm.count("input"))
  {
    throw UsageError{ "--seeds makes one random start per seed; it takes no --input" };
  }
  if (!collapse.empty())
  {
    throw UsageError{ "--collapse names cells of one network; it takes no --seeds" };
  }
  return SimulateEnsemble(vm, spec, ParseSeeds(vm["seeds"].as<std::string>()));
}

} // namespace app
} // namespace foam
