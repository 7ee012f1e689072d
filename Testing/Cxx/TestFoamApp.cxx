// The foam program as a user runs it: help, outputs, reproducibility, config files, and one clear
// line on stderr with a non-zero exit and no output file for every bad option.
#include "FoamEquilibrium.h"
#include "FoamFrame.h"
#include "FoamMesh.h"
#include "FoamNetworkFile.h"
#include "FoamTestUtilities.h"
#include "FoamText.h"
#include "FoamPolyData.h"
#include "FoamTimeSeries.h"
#include "FoamValidate.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkStringArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <fstream>
#include <iostream>
#include <set>
#include <vector>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace
{
struct Result
{
  int code = -1;
  std::string out;
  std::string err;
};

std::string Slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Temp(const std::string& name)
{
  return testing::TempDir() + "foamapp-" + std::to_string(::getpid()) + "-" + name;
}

Result Foam(const std::string& args)
{
  const std::string o = Temp("stdout.txt"), e = Temp("stderr.txt");
  const std::string cmd =
    std::string("'") + FOAM_EXECUTABLE + "' " + args + " > '" + o + "' 2> '" + e + "' < /dev/null";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(o);
  r.err = Slurp(e);
  std::remove(o.c_str());
  std::remove(e.c_str());
  return r;
}

bool Exists(const std::string& path)
{
  return std::ifstream(path).good();
}

int Lines(const std::string& s)
{
  int n = 0;
  for (char c : s)
  {
    n += c == '\n';
  }
  return n;
}
} // namespace

TEST(FoamApp, Help)
{
  Result r = Foam("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("generate"), std::string::npos);
  r = Foam("generate --help");
  EXPECT_EQ(r.code, 0);
  for (const char* o : { "--cells", "--seed", "--boundary", "--kind", "--lloyd", "--config",
         "--from", "--output" })
  {
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  }
  for (const char* c : { "generate", "relax", "simulate", "analyze", "render", "export", "check" })
  {
    r = Foam(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find(std::string("Usage: foam ") + c), std::string::npos) << c << ": " << r.out;
    EXPECT_NE(Foam("--help").out.find(std::string("  ") + c + " "), std::string::npos) << c;
  }
  r = Foam("");
  EXPECT_NE(r.code, 0);
  r = Foam("frobnicate");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
}

TEST(FoamApp, GenerateWritesAValidNetwork)
{
  const std::string out = Temp("gen.vtp");
  const Result r = Foam("generate --cells 300 --seed 5 --boundary periodic -o '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("300 cells"), std::string::npos) << r.out;
  foam::Mesh m;
  std::string err;
  ASSERT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
  EXPECT_TRUE(foam::Validate(m).Ok());
  EXPECT_EQ(m.NumberOfCells(), 300);
  EXPECT_TRUE(m.IsPeriodic());
  std::remove(out.c_str());
}

TEST(FoamApp, EveryKind)
{
  const std::string out = Temp("kind.vtp");
  for (const char* args : { "--kind voronoi", "--kind voronoi --boundary periodic --lloyd 3",
         "--kind honeycomb --cells 100", "--kind honeycomb --boundary periodic --cells 100",
         "--kind double", "--kind double --ratio 2.5", "--kind triple", "--kind flower --sides 7",
         "--kind flower --cells 5", "--kind voronoi --cells 2" })
  {
    const Result r = Foam(std::string("generate ") + args + " -q -o '" + out + "'");
    EXPECT_EQ(r.code, 0) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    foam::Mesh m;
    std::string err;
    EXPECT_TRUE(foam::ReadNetworkFile(out, m, &err)) << args << ": " << err;
    std::remove(out.c_str());
  }
}

TEST(FoamApp, SameSeedSameBytesAndConfigFile)
{
  const std::string a = Temp("a.vtp"), b = Temp("b.vtp"), c = Temp("c.vtp"), cfg = Temp("o.cfg");
  ASSERT_EQ(Foam("generate -n 500 -s 9 --lloyd 2 -q -o '" + a + "'").code, 0);
  ASSERT_EQ(Foam("generate -n 500 -s 9 --lloyd 2 -q -o '" + b + "'").code, 0);
  EXPECT_EQ(Slurp(a), Slurp(b));
  {
    std::ofstream f(cfg);
    f << "# a config file\ncells = 500\nseed = 9\nlloyd = 2\n";
  }
  ASSERT_EQ(Foam("generate --config '" + cfg + "' -q -o '" + c + "'").code, 0);
  EXPECT_EQ(Slurp(a), Slurp(c));
  // The command line wins over the file.
  ASSERT_EQ(Foam("generate --config '" + cfg + "' --seed 10 -q -o '" + c + "'").code, 0);
  EXPECT_NE(Slurp(a), Slurp(c));
  for (const auto& p : { a, b, c, cfg })
  {
    std::remove(p.c_str());
  }
}

TEST(FoamApp, FromAPlainPolygonFileWithAGhostPressure)
{
  const std::string out = Temp("from-pg.vtp"), again = Temp("again.vtp");
  ASSERT_EQ(Foam("generate -q --from '" + std::string(FOAMVTK_DATA_DIR) +
              "/Reader/plain-hexagons.vtp' --ghost-pressure 2.5 -o '" + out + "'")
              .code,
    0);
  foam::Mesh m;
  std::string err;
  ASSERT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
  EXPECT_EQ(m.cells[m.ghost].pressure, 2.5);
  // Our own file carries its pressures: changing them on the way in is refused.
  const Result r = Foam("generate --from '" + out + "' --ghost-pressure 3 -o '" + again + "'");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--ghost-pressure cannot change"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(again));
  std::remove(out.c_str());
}

TEST(FoamApp, FromAPlainPolygonFile)
{
  const std::string out = Temp("from.vtp");
  const Result r = Foam("generate --from '" + std::string(FOAMVTK_DATA_DIR) +
    "/Reader/plain-tiles.vtp' --rescale -o '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  foam::Mesh m;
  std::string err;
  ASSERT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
  EXPECT_EQ(m.NumberOfCells(), 7);
  std::remove(out.c_str());
}

TEST(FoamApp, FromPlainPolygonsOfAPeriodicFoam)
{
  // A periodic frame without our field arrays, as another program would pass it on: the period
  // is found, said, and the torus comes back; --boundary free reads it as a cluster instead.
  foam::Mesh torus;
  std::string err;
  ASSERT_TRUE(foam::ReadNetworkFile(
    std::string(FOAMVTK_DATA_DIR) + "/Coarsening/torus-five-cells.vtp", torus, &err)) << err;
  vtkSmartPointer<vtkPolyData> frame = foam::MeshToPolyData(torus);
  vtkNew<vtkPolyData> plain;
  plain->SetPoints(frame->GetPoints());
  plain->SetPolys(foam::StripsAsPolygons(frame, nullptr)->GetPolys());
  const std::string in = Temp("plain-torus.vtp"), out = Temp("from-torus.vtp");
  ASSERT_TRUE(foam::WritePolyDataFile(plain, in, &err)) << err;
  Result r = Foam("generate --from '" + in + "' -o '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("read as a periodic tessellation of period"), std::string::npos) << r.out;
  foam::Mesh m;
  ASSERT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
  EXPECT_TRUE(m.IsPeriodic());
  EXPECT_EQ(m.NumberOfCells(), torus.NumberOfCells());
  EXPECT_NEAR(m.lx, torus.lx, 1e-12 * torus.lx);
  EXPECT_NEAR(m.ly, torus.ly, 1e-12 * torus.ly);
  r = Foam("generate --from '" + in + "' --boundary free -o '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("read as a free cluster (as asked)"), std::string::npos) << r.out;
  ASSERT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
  EXPECT_FALSE(m.IsPeriodic());
  // relax reads it the same way: back to the torus's equilibrium.
  r = Foam("relax '" + in + "' -o '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
  EXPECT_TRUE(m.IsPeriodic());
  // Our own file carries its boundary.
  r = Foam("generate --from '" + std::string(FOAMVTK_DATA_DIR) +
    "/Coarsening/torus-five-cells.vtp' --boundary free -o '" + out + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("carries its own boundary"), std::string::npos) << r.err;
  std::remove(in.c_str());
  std::remove(out.c_str());
}

struct BadCase
{
  const char* args;
  const char* words;
};

void PrintTo(const BadCase& c, std::ostream* os)
{
  *os << c.args;
}

class FoamAppBadOptions : public ::testing::TestWithParam<BadCase>
{
};

TEST_P(FoamAppBadOptions, OneLineNonZeroNoFile)
{
  const std::string out = Temp("bad.vtp");
  std::remove(out.c_str());
  std::string args = GetParam().args;
  const auto at = args.find("@DATA@");
  if (at != std::string::npos)
  {
    args.replace(at, 6, FOAMVTK_DATA_DIR);
  }
  // Unless the case is about the output option itself, write to a fresh file name.
  const auto noOutput = args.find("NOOUTPUT");
  if (noOutput != std::string::npos)
  {
    args.erase(noOutput);
  }
  else if (args.find("-o ") == std::string::npos)
  {
    args += " -o '" + out + "'";
  }
  const Result r = Foam("generate " + args);
  EXPECT_NE(r.code, 0) << args;
  EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
  EXPECT_NE(r.err.find(GetParam().words), std::string::npos) << args << ": " << r.err;
  EXPECT_EQ(r.err.rfind("foam generate: error: ", 0), 0u) << r.err;
  EXPECT_FALSE(Exists(out)) << args;
}

INSTANTIATE_TEST_SUITE_P(Cases, FoamAppBadOptions,
  ::testing::Values(BadCase{ "--cells -5", "--cells" }, BadCase{ "--cells 1", "--cells" },
    BadCase{ "--cells many", "cells" }, BadCase{ "--cells 999999999999", "--cells" },
    BadCase{ "--boundary torus", "--boundary" }, BadCase{ "--kind blob", "--kind" },
    BadCase{ "--lloyd -1", "--lloyd" }, BadCase{ "--polydispersity nan", "--polydispersity" },
    BadCase{ "--polydispersity -0.5", "--polydispersity" }, BadCase{ "--seed -3", "--seed" },
    BadCase{ "--gamma -1 --kind double", "--gamma" }, BadCase{ "--frobnicate", "frobnicate" },
    BadCase{ "--kind double --boundary periodic", "free boundary only" },
    BadCase{ "--kind triple --cells 4", "3 cells" },
    BadCase{ "--kind flower --sides 5 --cells 9", "6 cells" },
    BadCase{ "--ratio 2", "--ratio applies to --kind double only" },
    BadCase{ "--kind honeycomb --boundary periodic --cells 7", "impossible" },
    BadCase{ "--cells 10 -o /tmp/x.txt", "must end in .vtp" },
    BadCase{ "--cells 10 -o /nonexistent-dir/x.vtp", "cannot write" },
    BadCase{ "--config /nonexistent.cfg", "cannot read config file" },
    BadCase{ "--from /nonexistent.vtp", "no such file" },
    BadCase{ "--from @DATA@/Reader/bad-squares.vtp", "not a trivalent network" },
    BadCase{ "--from @DATA@/Reader/bad-truncated.vtp", "cannot read" },
    BadCase{ "--from @DATA@/Reader/plain-tiles.vtp --cells 5", "--from cannot be combined" },
    BadCase{ "--cells 10 NOOUTPUT", "--output" },
    BadCase{ "--from @DATA@/Reader/plain-tiles.vtp --lloyd 3", "--from cannot be combined" },
    BadCase{ "--cells 10 --tile 2,2", "only apply with --from" },
    BadCase{ "--cells 10 --renumber", "only apply with --from" },
    BadCase{ "--from @DATA@/Reader/plain-tiles.vtp --tile 2,2", "only a periodic network" },
    BadCase{ "--from @DATA@/Analysis/relaxed.vtp --tile 2x2", "--tile takes two counts" },
    BadCase{ "--from @DATA@/Analysis/relaxed.vtp --tile 0,3", "--tile takes two counts" },
    BadCase{ "--cells 10 --threads -2", "--threads" },
    BadCase{ "--from @DATA@/Reader/plain-hexagons.vtp --boundary periodic",
      "not a periodic tessellation" },
    BadCase{ "--from @DATA@/Reader/plain-hexagons.vtp --boundary torus", "--boundary" }),
  [](const ::testing::TestParamInfo<BadCase>& p) { return "Case" + std::to_string(p.index); });

TEST(FoamApp, InterruptedRunLeavesNoPartialFile)
{
  // A large network takes seconds to make and write; stop it part way, at whatever stage it is.
  const std::string dir = Temp("interrupt");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str()), 0);
  const std::string out = dir + "/big.vtp";
  for (const char* delay : { "0.5", "2.5", "4" })
  {
    const std::string cmd = std::string("'") + FOAM_EXECUTABLE + "' generate -q --cells 400000 -o '" +
      out + "' & pid=$!; sleep " + delay + "; kill -TERM $pid; wait $pid; exit 0";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    // Either no file at all, or a complete one; never a temporary left behind.
    if (Exists(out))
    {
      foam::Mesh m;
      std::string err;
      EXPECT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
      EXPECT_EQ(m.NumberOfCells(), 400000);
      std::remove(out.c_str());
    }
    const std::string listing = Temp("listing.txt");
    ASSERT_EQ(std::system(("ls -A '" + dir + "' > '" + listing + "'").c_str()), 0);
    EXPECT_EQ(Slurp(listing), "") << "after " << delay << " s";
    std::remove(listing.c_str());
  }
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, RelaxWritesAnEquilibriumWithItsReport)
{
  const std::string in = Temp("relax-in.vtp"), out = Temp("relax-out.vtp");
  ASSERT_EQ(Foam("generate -q --cells 200 --seed 4 -o '" + in + "'").code, 0);
  const Result r = Foam("relax '" + in + "' -o '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("converged after"), std::string::npos) << r.out;
  foam::Mesh m;
  std::string err;
  ASSERT_TRUE(foam::ReadNetworkFile(out, m, &err)) << err;
  ASSERT_TRUE(foam::Validate(m).Ok());
  const foam::EquilibriumReport measured = foam::Measure(m, foam::SolveOptions());
  EXPECT_TRUE(measured.converged) << measured.ToString();
  vtkSmartPointer<vtkPolyData> pd = foam::ReadPolyDataFile(out, &err);
  ASSERT_TRUE(pd);
  ASSERT_NE(pd->GetFieldData()->GetArray("FoamRelaxConverged"), nullptr);
  EXPECT_EQ(pd->GetFieldData()->GetArray("FoamRelaxConverged")->GetComponent(0, 0), 1.0);
  EXPECT_EQ(pd->GetFieldData()->GetArray("FoamGamma")->GetComponent(0, 0), 0.00025);
  // generate --relax does both in one go, with the same result.
  const std::string both = Temp("relax-both.vtp");
  ASSERT_EQ(Foam("generate -q --cells 200 --seed 4 --relax -o '" + both + "'").code, 0);
  foam::Mesh m2;
  ASSERT_TRUE(foam::ReadNetworkFile(both, m2, &err)) << err;
  std::string why;
  EXPECT_TRUE(foam::SameNetwork(m, m2, &why)) << why;
  for (const auto& p : { in, out, both })
  {
    std::remove(p.c_str());
  }
}

TEST(FoamApp, RelaxEstimatesAStraightenedStartUnlessTold)
{
  const std::string in = Temp("estimate-in.vtp"), relaxed = Temp("estimate-relaxed.vtp"),
                    straight = Temp("estimate-straight.vtp"), a = Temp("estimate-a.vtp"),
                    b = Temp("estimate-b.vtp");
  ASSERT_EQ(Foam("generate -q --cells 200 --seed 4 -o '" + in + "'").code, 0);
  ASSERT_EQ(Foam("relax -q '" + in + "' -o '" + relaxed + "'").code, 0);
  ASSERT_EQ(Foam("generate -q --from '" + relaxed + "' --straighten -o '" + straight + "'").code, 0);
  const Result on = Foam("relax '" + straight + "' -o '" + a + "' --t-dist 0");
  const Result off = Foam("relax '" + straight + "' -o '" + b + "' --t-dist 0 --no-start-estimate");
  ASSERT_EQ(on.code, 0) << on.err;
  ASSERT_EQ(off.code, 0) << off.err;
  const std::string said = "start pressures and arcs from the cells' turning";
  EXPECT_NE(on.out.find(said), std::string::npos) << on.out;
  EXPECT_EQ(off.out.find(said), std::string::npos) << off.out;
  // The frames say so.
  std::string err;
  for (const auto& [file, expected] : { std::pair<std::string, double>{ a, 1.0 }, { b, 0.0 } })
  {
    vtkSmartPointer<vtkPolyData> pd = foam::ReadPolyDataFile(file, &err);
    ASSERT_TRUE(pd) << err;
    ASSERT_NE(pd->GetFieldData()->GetArray("FoamRelaxStartEstimated"), nullptr);
    EXPECT_EQ(pd->GetFieldData()->GetArray("FoamRelaxStartEstimated")->GetComponent(0, 0), expected);
  }
  // A raw network is not estimated.
  const Result raw = Foam("relax '" + in + "' -o '" + b + "'");
  ASSERT_EQ(raw.code, 0) << raw.err;
  EXPECT_EQ(raw.out.find(said), std::string::npos) << raw.out;
  // Both reach the same network.
  foam::Mesh ma, mb;
  ASSERT_TRUE(foam::ReadNetworkFile(a, ma, &err)) << err;
  ASSERT_TRUE(foam::ReadNetworkFile(relaxed, mb, &err)) << err;
  EXPECT_NEAR(foam::Measure(ma, foam::SolveOptions()).energy / foam::Measure(mb, foam::SolveOptions()).energy, 1.0, 1e-10);
  for (const auto& p : { in, relaxed, straight, a, b })
  {
    std::remove(p.c_str());
  }
}

TEST(FoamApp, RelaxTakesStepsAtAWrongInertiaWhenTold)
{
  // --inertia-free-steps (NewtonOptions::inertiaFreeSteps): a raw 1,000-cell torus (seed 6)
  // takes some steps from factorizations with a few negative eigenvalues too many, and says
  // so; without the option none. Both write a valid equilibrium.
  const std::string in = Temp("inertia-in.vtp"), a = Temp("inertia-a.vtp"),
                    b = Temp("inertia-b.vtp");
  ASSERT_EQ(Foam("generate -q --cells 1000 --seed 6 --boundary periodic -o '" + in + "'").code, 0);
  const Result on = Foam("relax '" + in + "' -o '" + a + "' --inertia-free-steps");
  const Result off = Foam("relax '" + in + "' -o '" + b + "'");
  ASSERT_EQ(on.code, 0) << on.err;
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_NE(on.out.find("steps at a wrong inertia)"), std::string::npos) << on.out;
  EXPECT_EQ(off.out.find("steps at a wrong inertia"), std::string::npos) << off.out;
  for (const std::string& file : { a, b })
  {
    foam::Mesh m;
    std::string err;
    ASSERT_TRUE(foam::ReadNetworkFile(file, m, &err)) << err;
    EXPECT_TRUE(foam::Validate(m).Ok());
    const foam::EquilibriumReport r = foam::Measure(m, foam::SolveOptions());
    EXPECT_LT(r.maxAreaError, 1e-9);
    EXPECT_LT(r.maxAngleError, 1e-6); // degrees
  }
  for (const auto& p : { in, a, b })
  {
    std::remove(p.c_str());
  }
}

TEST(FoamApp, RelaxBadOptions)
{
  const std::string in = Temp("relax-bad-in.vtp"), out = Temp("relax-bad-out.vtp");
  ASSERT_EQ(Foam("generate -q --cells 20 -o '" + in + "'").code, 0);
  for (const char* args : { "--gamma -1", "--gamma nan", "--t-dist -0.1",
         "--solver magic", "--max-iterations 0", "--area-tolerance 0", "--threads 5000",
         "--max-memory -1", "--flip-patch -1" })
  {
    const Result r = Foam("relax '" + in + "' -o '" + out + "' " + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(Exists(out)) << args;
  }
  Result r = Foam("relax /nonexistent.vtp -o '" + out + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  r = Foam("relax -o '" + out + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no input"), std::string::npos) << r.err;
  r = Foam("relax --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--t-dist"), std::string::npos);
  // A factorization larger than --max-memory is refused before it starts, with its size (the
  // state is written unchanged, exit 3 like every solve that does not converge).
  r = Foam("relax '" + in + "' -o '" + out + "' --max-memory 0.0001");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("would need"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than the limit of"), std::string::npos) << r.err;
  std::remove(out.c_str());
  // The coloured Gauss-Seidel is selectable and reaches a warm equilibrium.
  const std::string relaxed = Temp("relax-relaxed.vtp"), warm = Temp("relax-warm.vtp");
  ASSERT_EQ(Foam("relax -q '" + in + "' -o '" + relaxed + "'").code, 0);
  ASSERT_EQ(Foam("generate -q --from '" + relaxed + "' --polydispersity 0.001 -o '" + warm + "'").code, 0);
  r = Foam("relax '" + warm + "' -o '" + out + "' --solver gauss-seidel-coloured --threads 2 --max-iterations 1000");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(": converged"), std::string::npos) << r.out;
  std::remove(relaxed.c_str());
  std::remove(warm.c_str());
  std::remove(out.c_str());
  EXPECT_FALSE(Exists(out));
  std::remove(in.c_str());
}

// ---- foam simulate ---------------------------------------------------------------------------

namespace
{
/** The frames a .pvd lists; each must exist and hold a valid network with its FoamStep. */
/** The series in dir is complete and valid, and nothing else is there (but the run record of a
 *  run of an ensemble, when `ensembleRun`). */
std::vector<foam::TimeSeriesWriter::Frame> CheckSeries(const std::string& dir, bool ensembleRun = false)
{
  std::vector<foam::TimeSeriesWriter::Frame> frames;
  std::string err;
  EXPECT_TRUE(foam::TimeSeriesWriter::ReadIndex(dir + "/foam.pvd", frames, &err)) << err;
  std::set<std::string> listed{ "foam.pvd" };
  if (ensembleRun)
  {
    listed.insert("run.csv");
  }
  for (const auto& f : frames)
  {
    listed.insert(f.file);
    vtkSmartPointer<vtkPolyData> pd = foam::ReadPolyDataFile(dir + "/" + f.file, &err);
    EXPECT_TRUE(pd) << f.file << ": " << err;
    if (!pd)
    {
      continue;
    }
    foam::Mesh m;
    EXPECT_TRUE(foam::PolyDataToMesh(pd, m, &err)) << err;
    EXPECT_TRUE(foam::Validate(m).Ok()) << f.file;
    EXPECT_EQ(pd->GetFieldData()->GetArray("FoamStep")->GetComponent(0, 0), f.step);
    EXPECT_EQ(pd->GetFieldData()->GetArray("FoamTime")->GetComponent(0, 0), f.time);
    // The films of every frame beside it, as part 1 of its time step.
    EXPECT_EQ(f.films, "foam_films_" + f.file.substr(5));
    listed.insert(f.films);
    vtkSmartPointer<vtkPolyData> films = foam::ReadPolyDataFile(dir + "/" + f.films, &err);
    EXPECT_TRUE(films && foam::CheckFilmsPolyData(films, m, &err)) << f.films << ": " << err;
  }
  // Nothing else in the folder: no stray temporary files, no unlisted frames.
  const std::string listing = Temp("series-listing.txt");
  EXPECT_EQ(std::system(("ls -A '" + dir + "' > '" + listing + "'").c_str()), 0);
  std::istringstream in(Slurp(listing));
  std::set<std::string> present;
  for (std::string line; std::getline(in, line);)
  {
    present.insert(line);
  }
  std::remove(listing.c_str());
  EXPECT_EQ(present, listed);
  return frames;
}

foam::Mesh FrameMesh(const std::string& file)
{
  foam::Mesh m;
  std::string err;
  EXPECT_TRUE(foam::ReadNetworkFile(file, m, &err)) << err;
  return m;
}
} // namespace

TEST(FoamApp, SimulateWritesAParaViewSeries)
{
  const std::string dir = Temp("sim-series");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const Result r = Foam("simulate --cells 80 --seed 4 --steps 30 --every 4 -o '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("simulated steps 0 to 30"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("step 30: "), std::string::npos) << r.err; // the progress line
  const auto frames = CheckSeries(dir);
  std::vector<int> steps;
  for (const auto& f : frames)
  {
    steps.push_back(f.step);
  }
  EXPECT_EQ(steps, (std::vector<int>{ 0, 4, 8, 12, 16, 20, 24, 28, 30 }));
  const std::string pvd = Slurp(dir + "/foam.pvd");
  EXPECT_NE(pvd.find("<DataSet timestep=\"28\" group=\"\" part=\"0\" name=\"Bubbles\" file=\"foam_000028.vtp\"/>"), std::string::npos) << pvd;
  vtkSmartPointer<vtkPolyData> last = foam::ReadPolyDataFile(dir + "/foam_000030.vtp", nullptr);
  ASSERT_TRUE(last);
  for (const char* name : { "FoamGamma", "FoamKappa", "FoamDt", "FoamTDist", "FoamTArea",
         "FoamStepT1", "FoamStepT2", "FoamRelaxConverged", "FoamRelaxMaxAreaError" })
  {
    EXPECT_NE(last->GetFieldData()->GetAbstractArray(name), nullptr) << name;
  }
  EXPECT_EQ(last->GetFieldData()->GetArray("FoamRelaxConverged")->GetComponent(0, 0), 1.0);
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateStopsWhenAFrameCannotBeWritten)
{
  // Frames are written in the background while the next step is solved: a frame that cannot be
  // written (here a folder in the way of frame 3's name) stops the run with its error and a
  // non-zero exit, and the index lists exactly the frames before it, complete.
  const std::string dir = Temp("sim-blocked");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "/foam_000003.vtp/x'").c_str()), 0);
  const Result r = Foam("simulate -q --cells 80 --seed 4 --steps 8 -o '" + dir + "'");
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("foam_000003.vtp"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err; // one line
  ASSERT_EQ(std::system(("rm -r '" + dir + "/foam_000003.vtp'").c_str()), 0);
  std::vector<int> steps;
  for (const auto& f : CheckSeries(dir)) // and nothing else in the folder
  {
    steps.push_back(f.step);
  }
  EXPECT_EQ(steps, (std::vector<int>{ 0, 1, 2 }));
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateFramesSayHowTheirEquilibriumWasReached)
{
  // A 100-cell torus with log-normal targets (CV 1, seed 1): its first equilibrium is reached
  // only in stages of the targets, and its first step of dt 120 only in parts of dt. The frames
  // say so: FoamRelaxStages and FoamStepParts, as the progress line does. (Steps of dt 30 and
  // then 60 needed parts too, until cells that loop at every trial were repaired at once and
  // small cells that the solve's flips leave three-sided vanished in it; CV 0.5 and dt 120 were
  // enough until stiff steps changed the pressures by the gradient alone.)
  const std::string dir = Temp("sim-stages-parts");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const Result r = Foam("simulate --cells 100 --seed 1 --boundary periodic --polydispersity 1 "
                        "--gas diffusion --dt 120 --steps 1 -o '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.err.find("parts of dt)"), std::string::npos) << r.err;
  CheckSeries(dir);
  auto field = [&](const std::string& file, const char* name) {
    vtkSmartPointer<vtkPolyData> pd = foam::ReadPolyDataFile(dir + "/" + file, nullptr);
    vtkDataArray* a = pd ? pd->GetFieldData()->GetArray(name) : nullptr;
    return a ? a->GetComponent(0, 0) : -1.0;
  };
  EXPECT_GE(field("foam_000000.vtp", "FoamRelaxStages"), 4.0);
  EXPECT_EQ(field("foam_000000.vtp", "FoamStepParts"), 1.0);
  EXPECT_EQ(field("foam_000000.vtp", "FoamRelaxConverged"), 1.0);
  const double parts = field("foam_000001.vtp", "FoamStepParts");
  EXPECT_GE(parts, 2.0);
  EXPECT_NE(r.err.find("(in " + std::to_string(static_cast<int>(parts)) + " parts of dt)"),
    std::string::npos) << r.err;
  EXPECT_EQ(field("foam_000001.vtp", "FoamRelaxConverged"), 1.0);
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateATorusWhoseLastRemovalsAreRefusedEnds)
{
  // Data/Coarsening/torus-four-cells-refused.vtp: step 20,370 of `foam simulate --cells 300
  // --seed 2 --boundary periodic`, four cells (sides 8, 8, 4, 4) whose 4-sided cells have shrunk
  // to the floor target and cannot be removed; every step then only refuses their removal. The
  // run ran for ever (454,479 steps in 15 minutes); now it ends, exit 0, and says why.
  const std::string dir = Temp("sim-torus-refused");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const Result r = Foam("simulate -i '" + std::string(FOAMVTK_DATA_DIR) +
    "/Coarsening/torus-four-cells-refused.vtp' --steps 20870 -o '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("every removal of a small cell was refused"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("stopped at the step limit"), std::string::npos) << r.out;
  const auto frames = CheckSeries(dir);
  ASSERT_GE(frames.size(), 2u);
  EXPECT_LT(frames.back().step, 20370 + 100);
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateATorusToItsEnd)
{
  // The last five cells of a periodic run (Data/Coarsening/torus-five-cells.vtp): the run ends
  // cleanly (exit 0) at its last equilibrium, says why, and every frame is valid.
  const std::string dir = Temp("sim-torus");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const Result r = Foam("simulate -i '" + std::string(FOAMVTK_DATA_DIR) +
    "/Coarsening/torus-five-cells.vtp' --every 25 -o '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("cells are left and the foam cannot coarsen further"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrap around the torus"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("did not reach equilibrium"), std::string::npos) << r.err;
  const auto frames = CheckSeries(dir);
  ASSERT_GE(frames.size(), 2u);
  vtkSmartPointer<vtkPolyData> last = foam::ReadPolyDataFile(dir + "/" + frames.back().file, nullptr);
  ASSERT_TRUE(last);
  EXPECT_EQ(last->GetFieldData()->GetArray("FoamRelaxConverged")->GetComponent(0, 0), 1.0);
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateResumedOrInterruptedRunsMatchAStraightRun)
{
  const std::string straight = Temp("sim-straight"), resumed = Temp("sim-resumed"),
                    fromFrame = Temp("sim-from-frame"), killed = Temp("sim-killed");
  ASSERT_EQ(std::system(("rm -rf '" + straight + "' '" + resumed + "' '" + fromFrame + "' '" +
                          killed + "'").c_str()), 0);
  const std::string common = " -q --cells 150 --seed 2 --gas diffusion --kappa 60 ";
  ASSERT_EQ(Foam("simulate" + common + "--steps 40 -o '" + straight + "'").code, 0);
  const foam::Mesh end = FrameMesh(straight + "/foam_000040.vtp");
  std::string why;
  {
    SCOPED_TRACE("stopped at step 15, resumed");
    ASSERT_EQ(Foam("simulate" + common + "--steps 15 -o '" + resumed + "'").code, 0);
    ASSERT_EQ(Foam("simulate" + common + "--steps 40 --resume -o '" + resumed + "'").code, 0);
    CheckSeries(resumed);
    EXPECT_TRUE(foam::SameNetwork(FrameMesh(resumed + "/foam_000040.vtp"), end, &why)) << why;
    // The run's totals go on too: the vanished cells by side number, as in the straight run.
    auto vanished = [](const std::string& file) {
      return foam::ReadVanishedBySides(foam::ReadPolyDataFile(file, nullptr));
    };
    const std::vector<long long> total = vanished(straight + "/foam_000040.vtp");
    EXPECT_EQ(vanished(resumed + "/foam_000040.vtp"), total);
    EXPECT_NE(vanished(straight + "/foam_000015.vtp"), total) << "cells vanished after step 15";
  }
  {
    SCOPED_TRACE("started from a saved frame");
    ASSERT_EQ(Foam("simulate" + common + "--steps 40 -i '" + straight + "/foam_000023.vtp' -o '" +
                fromFrame + "'").code, 0);
    EXPECT_TRUE(foam::SameNetwork(FrameMesh(fromFrame + "/foam_000040.vtp"), end, &why)) << why;
  }
  {
    SCOPED_TRACE("killed part way, resumed");
    const std::string cmd = std::string("'") + FOAM_EXECUTABLE + "' simulate" + common +
      "--steps 40 -o '" + killed + "' & pid=$!; while kill -0 $pid 2>/dev/null; do n=$(grep -c "
      "'part=\"0\"' '" + killed + "/foam.pvd' 2>/dev/null); [ \"${n:-0}\" -ge 3 ] && break; "
      "sleep 0.05; done; kill -TERM $pid; wait $pid; exit 0"; // killed once three frames are on
                                                               // disk, however long that takes
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const auto frames = CheckSeries(killed); // complete frames only, and the index lists them
    std::cout << "killed after " << frames.size() << " frames\n";
    EXPECT_GE(frames.size(), 3u);
    EXPECT_LT(frames.size(), 41u) << "the run ended before it was killed";
    ASSERT_EQ(Foam("simulate" + common + "--steps 40 --resume -o '" + killed + "'").code, 0);
    CheckSeries(killed);
    EXPECT_TRUE(foam::SameNetwork(FrameMesh(killed + "/foam_000040.vtp"), end, &why)) << why;
  }
  EXPECT_EQ(std::system(("rm -rf '" + straight + "' '" + resumed + "' '" + fromFrame + "' '" +
                          killed + "'").c_str()), 0);
}

#ifdef FOAM_MPIEXEC
/**
 * mpirun as the tests start it. Under the sanitizers the ranks run without LeakSanitizer: Open
 * MPI's progress threads keep allocations in components it unloads at the end (unsuppressible,
 * and not ours); AddressSanitizer's other checks stay on.
 */
static std::string MpiRun()
{
  std::string run = std::string(FOAM_MPIEXEC) + " --allow-run-as-root --oversubscribe";
#ifdef FOAMVTK_SANITIZED
  const char* asan = std::getenv("ASAN_OPTIONS");
  run = "ASAN_OPTIONS='" + std::string(asan ? asan : "") + ":detect_leaks=0' " + run;
#endif
  return run;
}
#endif

TEST(FoamApp, EnsembleOverTwoRanksEqualsTheSeedsRunOneByOne)
{
#ifndef FOAM_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  // Issue 15: 8 seeds x 1,000 cells (fewer under the sanitizers) over 2 MPI ranks give the same
  // per-seed frames as the seeds run one by one with --seed, in the same folders; the manifest
  // lists every series, the table says which rank ran which seed.
  const long long cells = foamtest::Scaled(1000, 200);
  const int seeds = 8;
  const std::string mpi = Temp("ens-mpi"), single = Temp("ens-single");
  ASSERT_EQ(std::system(("rm -rf '" + mpi + "' '" + single + "'").c_str()), 0);
  const std::string common = foam::Cat(" --cells ", cells, " --boundary periodic --gas diffusion --steps 3 ");
  const std::string cmd = MpiRun() + " -n 2 '" +
    FOAM_EXECUTABLE + "' simulate --seeds 1-" + std::to_string(seeds) + common + "-o '" + mpi +
    "' > '" + Temp("ens-mpi.txt") + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(Temp("ens-mpi.txt"));
  const std::string out = Slurp(Temp("ens-mpi.txt"));
  EXPECT_NE(out.find("ensemble of 8 runs on 2 ranks"), std::string::npos) << out;
  for (int s = 1; s <= seeds; ++s)
  {
    const std::string dir = single + "/seed-" + std::to_string(s);
    ASSERT_EQ(Foam("simulate -q --seed " + std::to_string(s) + common + "-o '" + dir + "'").code, 0);
    SCOPED_TRACE(foam::Cat("seed ", s));
    const auto a = CheckSeries(mpi + "/seed-" + std::to_string(s), true);
    const auto b = CheckSeries(dir);
    ASSERT_EQ(a.size(), 4u);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t f = 0; f < a.size(); ++f)
    {
      EXPECT_EQ(a[f].step, b[f].step);
      EXPECT_EQ(a[f].file, b[f].file);
      std::string why;
      EXPECT_TRUE(foam::SameNetwork(FrameMesh(mpi + "/seed-" + std::to_string(s) + "/" + a[f].file),
        FrameMesh(dir + "/" + b[f].file), &why)) << a[f].file << ": " << why;
    }
  }
  std::string manifest;
  for (int s = 1; s <= seeds; ++s)
  {
    manifest += "seed-" + std::to_string(s) + "/foam.pvd\n";
  }
  EXPECT_EQ(Slurp(mpi + "/runs.txt"), manifest);
  const std::string table = Slurp(mpi + "/runs.csv");
  EXPECT_EQ(Lines(table), seeds + 1) << table;
  EXPECT_NE(table.find("\n1,0,0,0,3,"), std::string::npos) << table; // seed 1 on rank 0
  EXPECT_NE(table.find("\n2,1,0,0,3,"), std::string::npos) << table; // seed 2 on rank 1
  // The analysis reads the manifest: all 8 runs in the ensemble.
  const Result r = Foam("analyze --manifest '" + mpi + "/runs.txt' -o '" + mpi + "/stats'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ensemble of 8 series"), std::string::npos) << r.out;
  EXPECT_EQ(std::system(("rm -rf '" + mpi + "' '" + single + "' '" + Temp("ens-mpi.txt") + "'").c_str()), 0);
#endif
}

TEST(FoamApp, RelaxAndSimulateOverTwoRanksMatchOneRank)
{
#ifndef FOAM_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  // Issue 15: one foam's systems divided between 2 MPI ranks by PETSc (its parallel MUMPS): a raw
  // network with its T1 flips and a coarsening run reach the equilibria of one rank (the default
  // back-end) within the tolerance; rank 0 alone writes.
  const std::string dir = Temp("mpi-one-foam");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str()), 0);
  const std::string mpirun = MpiRun() + " -n 2 '" +
    FOAM_EXECUTABLE + "' ";
  for (const char* boundary : { "free", "periodic" })
  {
    SCOPED_TRACE(boundary);
    const std::string raw = dir + "/raw-" + boundary + ".vtp";
    ASSERT_EQ(Foam(foam::Cat("generate -q --cells ", foamtest::Scaled(400, 150), " --seed 3 --boundary ",
      boundary, " -o '", raw, "'")).code, 0);
    ASSERT_EQ(Foam("relax -q '" + raw + "' -o '" + dir + "/one.vtp'").code, 0);
    const std::string log = dir + "/two.txt";
    ASSERT_EQ(std::system((mpirun + "relax '" + raw + "' -o '" + dir + "/two.vtp' > '" + log + "' 2>&1").c_str()), 0)
      << Slurp(log);
    EXPECT_EQ(Lines(Slurp(log)), 1) << Slurp(log); // rank 0's report only
    const foam::Mesh one = FrameMesh(dir + "/one.vtp"), two = FrameMesh(dir + "/two.vtp");
    ASSERT_EQ(one.NumberOfCells(), two.NumberOfCells());
    const foam::SolveOptions o;
    const double e1 = foam::Measure(one, o).energy, e2 = foam::Measure(two, o).energy;
    EXPECT_NEAR(e1 / e2, 1.0, 1e-10);
    ASSERT_EQ(one.NumberOfJunctions(), two.NumberOfJunctions()); // the same flips
    EXPECT_LT(foamtest::JunctionDistanceModuloRigidMotion(one, two), 1e-8);
    vtkSmartPointer<vtkPolyData> pd = foam::ReadPolyDataFile(dir + "/two.vtp", nullptr);
    ASSERT_TRUE(pd);
    EXPECT_GT(pd->GetFieldData()->GetArray("FoamRelaxT1Flips")->GetComponent(0, 0), 0.0);
  }
  // A short coarsening run, free (imposed gas): the same frames within the tolerance.
  const std::string common = " --cells 200 --seed 4 --steps 4 ";
  ASSERT_EQ(Foam("simulate -q" + common + "-o '" + dir + "/run1'").code, 0);
  ASSERT_EQ(std::system((mpirun + "simulate -q" + common + "-o '" + dir + "/run2' > '" + dir +
    "/run2.txt' 2>&1").c_str()), 0) << Slurp(dir + "/run2.txt");
  const auto a = CheckSeries(dir + "/run1"), b = CheckSeries(dir + "/run2");
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t f = 0; f < a.size(); ++f)
  {
    SCOPED_TRACE(a[f].file);
    const foam::Mesh x = FrameMesh(dir + "/run1/" + a[f].file), y = FrameMesh(dir + "/run2/" + b[f].file);
    ASSERT_EQ(x.NumberOfCells(), y.NumberOfCells());
    const foam::SolveOptions o;
    EXPECT_NEAR(foam::Measure(x, o).energy / foam::Measure(y, o).energy, 1.0, 1e-10);
  }
  // What cannot be divided is refused, one line from rank 0.
  for (const char* bad : { "relax RAW -o X.vtp --solver gauss-seidel", "relax RAW -o X.vtp --linear-solver mumps",
         "simulate --cells 50 --steps 1 --max-seconds 5 -o RUN", "check RAW" })
  {
    std::string cmd = bad;
    cmd.replace(cmd.find(cmd.find("RAW") != std::string::npos ? "RAW" : "RUN"), 3,
      cmd.find("RAW") != std::string::npos ? "'" + dir + "/raw-free.vtp'" : "'" + dir + "/bad-run'");
    const std::size_t x = cmd.find("X.vtp");
    if (x != std::string::npos)
    {
      cmd.replace(x, 5, "'" + dir + "/bad.vtp'");
    }
    const std::string log = dir + "/bad.txt";
    const int code = std::system((mpirun + cmd + " > /dev/null 2> '" + log + "'").c_str());
    EXPECT_NE(code, 0) << bad;
    const std::string err = Slurp(log);
    EXPECT_EQ(err.find("error:"), err.rfind("error:")) << bad << ": " << err; // one rank says it
    EXPECT_NE(err.find("error:"), std::string::npos) << bad << ": " << err;
  }
  EXPECT_FALSE(Exists(dir + "/bad.vtp"));
  EXPECT_FALSE(Exists(dir + "/bad-run"));
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
#endif
}

TEST(FoamApp, RelaxIterativeReachesTheDirectEquilibriumOnOneAndTwoRanks)
{
  // Issue 15: --linear-solver iterative (GMRES with additive Schwarz) on a warm frame (a relaxed
  // network, its targets changed by 1 %): the direct back-end's equilibrium on one rank (four
  // blocks, from PETSc's options) and on two (a block each), within the tolerance.
  if (!foam::LinearBackendAvailable(foam::LinearBackend::Iterative))
  {
    GTEST_SKIP() << "built without PETSc";
  }
  const std::string dir = Temp("iterative");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str()), 0);
  const std::string raw = dir + "/raw.vtp", relaxed = dir + "/relaxed.vtp", warm = dir + "/warm.vtp";
  ASSERT_EQ(Foam(foam::Cat("generate -q --cells ", foamtest::Scaled(1000, 200), " --seed 3 -o '", raw,
    "'")).code, 0);
  ASSERT_EQ(Foam("relax -q '" + raw + "' -o '" + relaxed + "'").code, 0);
  ASSERT_EQ(Foam("generate -q --from '" + relaxed + "' --polydispersity 0.01 -o '" + warm + "'").code, 0);
  ASSERT_EQ(Foam("relax -q '" + warm + "' -o '" + dir + "/direct.vtp'").code, 0);
  const std::string exe = std::string("'") + FOAM_EXECUTABLE + "' relax '" + warm + "' --linear-solver iterative -o ";
  std::vector<std::string> runs = { "PETSC_OPTIONS='-foam_pc_asm_blocks 4' " + exe + "'" + dir +
    "/one.vtp'" };
#ifdef FOAM_MPIEXEC
  runs.push_back(MpiRun() + " -n 2 " + exe + "'" + dir + "/two.vtp'");
#endif
  const foam::Mesh direct = FrameMesh(dir + "/direct.vtp");
  for (std::size_t k = 0; k < runs.size(); ++k)
  {
    SCOPED_TRACE(runs[k]);
    const std::string log = dir + "/log.txt";
    ASSERT_EQ(std::system((runs[k] + " > '" + log + "' 2>&1").c_str()), 0) << Slurp(log);
    EXPECT_NE(Slurp(log).find("converged"), std::string::npos) << Slurp(log);
    const foam::Mesh m = FrameMesh(dir + (k == 0 ? "/one.vtp" : "/two.vtp"));
    ASSERT_EQ(m.NumberOfJunctions(), direct.NumberOfJunctions());
    const foam::SolveOptions o;
    EXPECT_NEAR(foam::Measure(m, o).energy / foam::Measure(direct, o).energy, 1.0, 1e-10);
    EXPECT_LT(foamtest::JunctionDistanceModuloRigidMotion(m, direct), 1e-8);
  }
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, EnsembleFromSeparateProcessesAndItsRefusals)
{
  // The same folders and one manifest when each seed is its own process, as from a job array
  // (here two at once, each finishing with the index rebuilt under a lock); a failed seed is
  // recorded, the others run, the exit code is not zero.
  const std::string dir = Temp("ens-array");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const std::string foam = std::string("'") + FOAM_EXECUTABLE + "' simulate -q --cells 60 --steps 2 -o '" + dir + "'";
  ASSERT_EQ(std::system((foam + " --seeds 1 & " + foam + " --seeds 2 & " + foam + " --seeds 3; wait; wait").c_str()), 0);
  EXPECT_EQ(Slurp(dir + "/runs.txt"), "seed-1/foam.pvd\nseed-2/foam.pvd\nseed-3/foam.pvd\n");
  EXPECT_EQ(Lines(Slurp(dir + "/runs.csv")), 4);
  // A seed whose start is refused (--cells 1 cannot make a foam): recorded with status 2.
  Result r = Foam("simulate -q --cells 1 --steps 1 --seeds 5 -o '" + dir + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("seed 5"), std::string::npos) << r.err;
  const std::string table = Slurp(dir + "/runs.csv");
  EXPECT_NE(table.find("\n5,0,2,"), std::string::npos) << table;
  EXPECT_EQ(Slurp(dir + "/runs.txt"), "seed-1/foam.pvd\nseed-2/foam.pvd\nseed-3/foam.pvd\n");
  // --resume with --seeds continues each seed's series.
  ASSERT_EQ(Foam("simulate -q --cells 60 --steps 4 --resume --seeds 1-2 -o '" + dir + "'").code, 0);
  EXPECT_EQ(CheckSeries(dir + "/seed-1", true).back().step, 4);
  EXPECT_EQ(CheckSeries(dir + "/seed-3", true).back().step, 2);
  for (const char* bad : { "--seeds 3-1", "--seeds 1,1", "--seeds x", "--seeds -2", "--seeds 1-2 --seed 3",
         "--seeds 1-2 -i nothing.vtp", "--seeds ''" })
  {
    r = Foam(std::string("simulate -q --cells 60 --steps 1 -o '") + dir + "-bad' " + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_EQ(Lines(r.err), 1) << bad << ": " << r.err;
  }
  EXPECT_FALSE(Exists(dir + "-bad"));
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateKilledAtAnyMomentListsExactlyItsCompleteFrames)
{
  // Kills at 40 moments of a run (after 1-4 frames are listed, then 0-49 ms more): every time the
  // index lists exactly the complete frames on disk and nothing else is left. Before the index's
  // rename and the clearing of the unlisted files were one step for the interrupt handler, 3 of
  // 60 such kills left an index that listed a frame whose files the handler had just removed
  // (and, with frames written in the background, stray temporary files); that binary failed this
  // test in one of two runs (a race: the test can miss it).
  const std::string dir = Temp("sim-kills");
  for (int i = 0; i < 40; ++i)
  {
    SCOPED_TRACE(foam::Cat("kill ", i));
    ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
    const std::string cmd = std::string("'") + FOAM_EXECUTABLE +
      "' simulate -q --cells 150 --seed 2 --gas diffusion --kappa 60 --steps 40 -o '" + dir +
      "' & pid=$!; while kill -0 $pid 2>/dev/null; do n=$(grep -c 'part=\"0\"' '" + dir +
      "/foam.pvd' 2>/dev/null); [ \"${n:-0}\" -ge " + std::to_string(1 + i % 4) +
      " ] && break; sleep 0.01; done; sleep 0.0" + std::to_string((i * 37) % 46 / 10) +
      std::to_string((i * 37) % 10) + "; kill -TERM $pid; wait $pid; exit 0";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    CheckSeries(dir); // the listed frames are complete, and nothing else is in the folder
  }
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateResumeRefusesAForeignIndexAndCleansStaleTemporaryFiles)
{
  const std::string dir = Temp("sim-resume-index");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const std::string common = " -q --cells 60 --seed 3 ";
  ASSERT_EQ(Foam("simulate" + common + "--steps 4 -o '" + dir + "'").code, 0);
  const std::string pvd = dir + "/foam.pvd";
  const std::string good = Slurp(pvd);
  auto withIndex = [&](const std::string& text) {
    std::ofstream(pvd, std::ios::trunc) << text;
    return Foam("simulate" + common + "--steps 6 --resume -o '" + dir + "'");
  };
  // An entry that names the index itself, one that names a folder, steps out of order.
  const std::string first = "file=\"foam_000000.vtp\"";
  ASSERT_NE(good.find(first), std::string::npos);
  std::string self = good, folder = good;
  self.replace(self.find(first), first.size(), "file=\"foam.pvd\"");
  ASSERT_EQ(::mkdir((dir + "/foam_000077.vtp").c_str(), 0777), 0);
  folder.replace(folder.find(first), first.size(), "file=\"foam_000077.vtp\"");
  std::string order = good;
  const std::string second = "file=\"foam_000001.vtp\"";
  order.replace(order.find(second), second.size(), "file=\"foam_000000.vtp\"");
  order.replace(order.find(first), first.size(), second);
  for (const std::string& bad : { self, folder, order })
  {
    const Result r = withIndex(bad);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot resume"), std::string::npos) << r.err;
    EXPECT_EQ(Slurp(pvd), bad) << "a refused resume leaves the index alone";
  }
  // A killed write's temporary files (of a process that is gone) are removed by the resume.
  const std::string stale = dir + "/foam_000005.vtp.tmp-4194303-12345";
  const std::string staleIndex = dir + "/foam.pvd.tmp-4194303-77";
  std::ofstream(stale) << "partial";
  std::ofstream(staleIndex) << "partial";
  ASSERT_EQ(::rmdir((dir + "/foam_000077.vtp").c_str()), 0);
  const Result r = withIndex(good);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(std::ifstream(stale).good());
  EXPECT_FALSE(std::ifstream(staleIndex).good());
  CheckSeries(dir);
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(FoamApp, SimulateResumeKeepsTheSeriesParameters)
{
  // Every frame carries the run's gas model (name, kappa, its von Neumann slope); a resumed run
  // takes the series' parameters, refuses different ones given explicitly, and its totals go on.
  const std::string dir = Temp("sim-params"), straight = Temp("sim-params-straight");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "' '" + straight + "'").c_str()), 0);
  const std::string common = " -q --cells 100 --seed 3 --gas diffusion --kappa 60 ";
  ASSERT_EQ(Foam("simulate" + common + "--steps 12 -o '" + straight + "'").code, 0);
  ASSERT_EQ(Foam("simulate" + common + "--steps 6 -o '" + dir + "'").code, 0);
  for (const char* other : { "--kappa 30", "--gas imposed", "--dt 2", "--t-dist 0.04", "--gamma 0.001" })
  {
    const Result r = Foam("simulate -q --resume --steps 12 -o '" + dir + "' " + other);
    EXPECT_EQ(r.code, 2) << other;
    EXPECT_NE(r.err.find("differs from the series'"), std::string::npos) << other << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
  }
  // Without the options: the series' diffusion with kappa 60, the same frames as a straight run.
  ASSERT_EQ(Foam("simulate -q --resume --steps 12 -o '" + dir + "'").code, 0);
  CheckSeries(dir);
  std::string err, why;
  vtkSmartPointer<vtkPolyData> last = foam::ReadPolyDataFile(dir + "/foam_000012.vtp", &err);
  vtkSmartPointer<vtkPolyData> reference = foam::ReadPolyDataFile(straight + "/foam_000012.vtp", &err);
  ASSERT_TRUE(last && reference) << err;
  vtkFieldData* fd = last->GetFieldData();
  EXPECT_EQ(vtkStringArray::SafeDownCast(fd->GetAbstractArray("FoamGasModel"))->GetValue(0), "diffusion");
  EXPECT_EQ(fd->GetArray("FoamKappa")->GetComponent(0, 0), 60.0);
  EXPECT_NEAR(fd->GetArray("FoamVonNeumannSlope")->GetComponent(0, 0),
    (2.0 * 3.14159265358979323846 / 3.0) * 0.00025 * 60.0, 1e-15);
  for (const char* total : { "FoamTotalT1", "FoamTotalT2" })
  {
    EXPECT_EQ(fd->GetArray(total)->GetComponent(0, 0),
      reference->GetFieldData()->GetArray(total)->GetComponent(0, 0)) << total;
  }
  EXPECT_TRUE(foam::SameNetwork(FrameMesh(dir + "/foam_000012.vtp"),
    FrameMesh(straight + "/foam_000012.vtp"), &why)) << why;
  EXPECT_EQ(std::system(("rm -rf '" + dir + "' '" + straight + "'").c_str()), 0);
}

TEST(FoamApp, SimulateStopsAtItsTimeLimitAndResumes)
{
  // Any step of a 300-cell foam takes longer than a millisecond: the run stops after step 1,
  // writes it although --every skips it, says why, and --resume goes on by one more step.
  const std::string dir = Temp("time-limit");
  std::system(("rm -rf '" + dir + "'").c_str());
  Result r = Foam("simulate --cells 300 --seed 2 --every 100 --max-seconds 0.001 -o '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("stopped at the time limit of 0.001 s"), std::string::npos) << r.out;
  std::vector<foam::TimeSeriesWriter::Frame> frames = CheckSeries(dir);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames.back().step, 1);
  r = Foam("simulate --resume --every 100 --max-seconds 0.001 -o '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  frames = CheckSeries(dir);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames.back().step, 2);
  r = Foam("simulate --cells 300 --max-seconds nan -o '" + dir + "-bad'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--max-seconds"), std::string::npos) << r.err;
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(FoamApp, NearlyStraightFilmsGoThroughEveryCommand)
{
  // A relaxed torus with one film's bulge set to 1e-13 (a radius of 10^12 periods): valid, and
  // every command ends with its usual result.
  const std::string torus = Temp("torus.vtp"), bent = Temp("torus-1e-13.vtp");
  ASSERT_EQ(Foam("generate -q --boundary periodic --cells 30 --seed 1 --relax -o '" + torus + "'")
              .code, 0);
  foam::Mesh m;
  std::string err;
  ASSERT_TRUE(foam::ReadNetworkFile(torus, m, &err)) << err;
  m.bulges[0] = 1e-13;
  ASSERT_TRUE(foam::Validate(m).Ok());
  ASSERT_TRUE(foam::WriteNetworkFile(m, bent, &err)) << err;
  const std::string out = Temp("bent-out"), relaxed = Temp("bent-relaxed.vtp");
  std::system(("rm -rf '" + out + "'").c_str());
  Result r = Foam("relax '" + bent + "' -o '" + relaxed + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  foam::Mesh back;
  EXPECT_TRUE(foam::ReadNetworkFile(relaxed, back, &err)) << err;
  r = Foam("simulate -q -i '" + bent + "' --steps 3 -o '" + out + "/run'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CheckSeries(out + "/run").size(), 4u);
  r = Foam("render '" + bent + "' --width 200 -o '" + out + "/pictures'");
  EXPECT_EQ(r.code, 0) << r.err;
  r = Foam("analyze '" + bent + "' -o '" + out + "/stats'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Exists(out + "/stats/summary.csv"));
  std::system(("rm -rf '" + out + "' '" + torus + "' '" + bent + "' '" + relaxed + "'").c_str());
}

TEST(FoamApp, CheckNamesEveryInvalidFrame)
{
  const std::string dir = Temp("check-series");
  std::system(("rm -rf '" + dir + "'").c_str());
  ASSERT_EQ(Foam("simulate -q --cells 100 --seed 3 --steps 3 -o '" + dir + "'").code, 0);
  Result r = Foam("check '" + dir + "/foam.pvd'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("checked 4 networks: 4 valid, 0 not"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  // A frame replaced by a file with a NaN point: named, one line, exit 1.
  ASSERT_EQ(std::system(("cp '" + std::string(FOAMVTK_DATA_DIR) + "/Reader/bad-nan.vtp' '" + dir +
                          "/foam_000002.vtp'").c_str()), 0);
  r = Foam("check -q '" + dir + "/foam.pvd' '" + std::string(FOAMVTK_DATA_DIR) +
    "/Analysis/relaxed.vtp'");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("foam_000002.vtp"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // The films of another frame (step 0's, before step 3's removals): named, one line, exit 1.
  ASSERT_EQ(std::system(("cp '" + dir + "/foam_films_000000.vtp' '" + dir + "/foam_films_000003.vtp'")
                          .c_str()), 0);
  r = Foam("check -q '" + dir + "/foam_000000.vtp' '" + dir + "/foam.pvd'");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(Lines(r.err), 2) << r.err;
  EXPECT_NE(r.err.find("foam_films_000003.vtp: there are "), std::string::npos) << r.err;
  r = Foam("check");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no file to check"), std::string::npos) << r.err;
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(FoamApp, SimulateBadOptions)
{
  const std::string dir = Temp("sim-bad");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const std::string data = FOAMVTK_DATA_DIR;
  for (const std::string& args : std::vector<std::string>{ "--gamma -1", "--t-dist 0", "--t-area -1", "--kappa nan",
         "--dt 0", "--gas osmosis", "--every 0", "--steps -2", "--cells 1", "--boundary torus",
         "-i /nonexistent.vtp", "-i " + data + "/Reader/bad-squares.vtp", "--resume",
         "--max-iterations 0", "--frobnicate", "--gas none", "--flip-patch 5000" })
  {
    const Result r = Foam("simulate --cells 20 " + args + " -o '" + dir + "'");
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(Exists(dir)) << args << ": no output may be left";
  }
  const Result h = Foam("simulate --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--t-area"), std::string::npos);
}

TEST(FoamApp, SimulateForcedCollapseWithoutGasExchange)
{
  // The paper's Figure 7: chosen cells of any side number collapse, nothing else changes.
  const std::string dir = Temp("sim-collapse");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const Result r =
    Foam("simulate -q --cells 60 --seed 4 --gas none --collapse 5,17,30 --steps 2 -o '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  CheckSeries(dir);
  auto ids = [](const foam::Mesh& m) {
    std::set<std::int64_t> s;
    for (foam::Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (!m.IsGhost(f))
      {
        s.insert(m.cells[f].id);
      }
    }
    return s;
  };
  const foam::Mesh start = FrameMesh(dir + "/foam_000000.vtp");
  const foam::Mesh one = FrameMesh(dir + "/foam_000001.vtp");
  const foam::Mesh two = FrameMesh(dir + "/foam_000002.vtp");
  std::set<std::int64_t> expected = ids(start);
  for (std::int64_t id : { 5, 17, 30 })
  {
    ASSERT_EQ(expected.erase(id), 1u);
  }
  EXPECT_EQ(ids(one), expected);
  EXPECT_EQ(ids(two), expected); // no gas exchange: nothing more goes
  vtkSmartPointer<vtkPolyData> pd = foam::ReadPolyDataFile(dir + "/foam_000001.vtp", nullptr);
  EXPECT_EQ(pd->GetFieldData()->GetArray("FoamStepT2")->GetComponent(0, 0), 3.0); // removals
  const Result bad = Foam("simulate -q --cells 60 --gas none --collapse 5,99999 -o '" + dir + "-bad'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  EXPECT_FALSE(Exists(dir + "-bad"));
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

// ---- foam analyze: data-driven regression on Data/Analysis ------------------------------------

namespace
{
struct AnalysisCase
{
  std::string name, input, options;
};

void PrintTo(const AnalysisCase& c, std::ostream* os)
{
  *os << c.name;
}

std::vector<AnalysisCase> AnalysisCases()
{
  std::vector<AnalysisCase> cases;
  std::istringstream in(Slurp(std::string(FOAMVTK_DATA_DIR) + "/Analysis/cases.tsv"));
  for (std::string line; std::getline(in, line);)
  {
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    std::istringstream fields(line);
    AnalysisCase c;
    std::getline(fields, c.name, '\t');
    std::getline(fields, c.input, '\t');
    std::getline(fields, c.options);
    cases.push_back(c);
  }
  return cases;
}

std::map<std::string, std::vector<std::string>> ReadCSV(const std::string& text)
{
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line))
  {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');)
    {
      cells.push_back(f);
    }
    if (!cells.empty())
    {
      rows[cells[0]] = std::vector<std::string>(cells.begin() + 1, cells.end());
    }
  }
  return rows;
}

class FoamAnalysisData : public ::testing::TestWithParam<AnalysisCase>
{
};
} // namespace

TEST_P(FoamAnalysisData, EveryNumberAsExpected)
{
  const AnalysisCase& c = GetParam();
  const std::string data = std::string(FOAMVTK_DATA_DIR) + "/Analysis/";
  const std::string dir = Temp("analysis-" + c.name);
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  // "-": no input file (the options name them, e.g. --manifest); @DATA@: the data folder.
  std::string options = c.options;
  for (auto at = options.find("@DATA@"); at != std::string::npos; at = options.find("@DATA@"))
  {
    options.replace(at, 6, FOAMVTK_DATA_DIR);
  }
  const std::string input = c.input == "-" ? std::string() : "'" + data + c.input + "' ";
  const Result r = Foam("analyze -q " + input + "-o '" + dir + "' " + options);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto got = ReadCSV(Slurp(dir + "/numbers.csv"));
  const auto expected = ReadCSV(Slurp(data + c.name + ".expected.csv"));
  ASSERT_FALSE(expected.empty()) << "no " << data << c.name << ".expected.csv";
  std::string problems;
  int bad = 0;
  for (const auto& [key, e] : expected)
  {
    const auto it = got.find(key);
    if (it == got.end())
    {
      problems += "  " + key + ": missing\n";
      ++bad;
      continue;
    }
    const std::string& g = it->second.at(0);
    const bool ok = (e.at(0) == "nan" && g == "nan") ||
      (e.at(0) != "nan" && g != "nan" &&
        std::abs(std::stod(g) - std::stod(e.at(0))) <= std::stod(e.at(1)));
    if (!ok)
    {
      problems += "  " + key + ": got " + g + ", expected " + e.at(0) + " +- " + e.at(1) + "\n";
      ++bad;
    }
  }
  for (const auto& [key, g] : got)
  {
    if (!expected.count(key))
    {
      problems += "  " + key + ": not in the expectation (got " + g.at(0) + ")\n";
      ++bad;
    }
  }
  if (bad)
  {
    const std::string out = std::string(FOAMVTK_TEST_OUTPUT_DIR) + "/" + c.name + ".got.csv";
    std::ofstream(out) << Slurp(dir + "/numbers.csv");
    ADD_FAILURE() << bad << " numbers differ for " << c.name << " (what it got: " << out
                  << "; to accept new numbers: bash scripts/regenerate-analysis-expectations.sh)\n"
                  << problems.substr(0, 4000);
  }
  // The honeycomb's physics, beside the regression: p(6) = 1 and mu2 = 0.
  if (c.name == "honeycomb")
  {
    EXPECT_EQ(got.at("sides.n6.p").at(0), "1");
    EXPECT_EQ(got.at("summary.mu2.value").at(0), "0");
  }
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

INSTANTIATE_TEST_SUITE_P(Data, FoamAnalysisData, ::testing::ValuesIn(AnalysisCases()),
  [](const ::testing::TestParamInfo<AnalysisCase>& p) {
    std::string n = p.param.name;
    for (char& ch : n)
    {
      ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    }
    return n;
  });

TEST(FoamApp, AnalyzeWritesTablesPlotsAndRefusesBadInput)
{
  const std::string data = std::string(FOAMVTK_DATA_DIR) + "/Analysis/";
  const std::string dir = Temp("analyze");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  const Result r = Foam("analyze '" + data + "series/series.pvd' -o '" + dir + "' --plots '" + dir + "/plots'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Aboav-Weaire"), std::string::npos) << r.out;
  for (const char* f : { "sides.csv", "summary.csv", "scaling.csv", "vonneumann.csv", "summary.txt", "numbers.csv" })
  {
    EXPECT_TRUE(Exists(dir + "/" + f)) << f;
  }
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0)
  {
    for (const char* f : { "pn.png", "aboav.png", "lewis.png", "vonneumann.png", "area.png" })
    {
      const std::string png = Slurp(dir + "/plots/" + f);
      EXPECT_GT(png.size(), 1000u) << f;
      EXPECT_EQ(png.substr(1, 3), "PNG") << f;
    }
  }
  else
  {
    EXPECT_NE(r.err.find("plots skipped"), std::string::npos) << r.err;
  }
  // Without gnuplot on the PATH: the tables still come, and a clear message.
  const std::string dir2 = Temp("analyze-nognuplot");
  const Result n = Foam("analyze '" + data + "honeycomb.vtp' -o '" + dir2 + "' --plots '" + dir2 + "/p'");
  ASSERT_EQ(n.code, 0) << n.err;
  const std::string cmd = "PATH=/nonexistent '" + std::string(FOAM_EXECUTABLE) + "' analyze -q '" + data +
    "honeycomb.vtp' -o '" + dir2 + "b' --plots '" + dir2 + "b/p' 2> '" + dir2 + ".err'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(Exists(dir2 + "b/sides.csv"));
  EXPECT_NE(Slurp(dir2 + ".err").find("gnuplot"), std::string::npos) << Slurp(dir2 + ".err");
  // Bad input: one line, non-zero, no output folder.
  const std::string bad = Temp("analyze-bad");
  for (const std::string& args : std::vector<std::string>{ "/nonexistent.vtp", data + "../Reader/bad-truncated.vtp",
         data + "cases.tsv", "--gamma -1 " + data + "honeycomb.vtp", "" })
  {
    const Result b = Foam("analyze " + args + " -o '" + bad + "'");
    EXPECT_EQ(b.code, 2) << args;
    EXPECT_EQ(Lines(b.err), 1) << args << ": " << b.err;
    EXPECT_FALSE(Exists(bad)) << args;
  }
  EXPECT_EQ(std::system(("rm -rf '" + dir + "' '" + dir2 + "' '" + dir2 + "b' '" + dir2 + ".err'").c_str()), 0);
}

namespace
{
/** A CSV table as rows of name -> value. */
std::vector<std::map<std::string, std::string>> ReadCSVRows(const std::string& path)
{
  std::istringstream in(Slurp(path));
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line);)
  {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');)
    {
      cells.push_back(c);
    }
    if (header.empty())
    {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k)
    {
      row[header[k]] = cells[k];
    }
    rows.push_back(row);
  }
  return rows;
}
} // namespace

TEST(FoamApp, AnalyzeAnEnsembleOfRuns)
{
  const std::string dir = Temp("ensemble");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  for (int seed = 1; seed <= 3; ++seed)
  {
    ASSERT_EQ(Foam("simulate -q --cells 60 --seed " + std::to_string(seed) + " --steps 12 -o '" + dir +
      "/run" + std::to_string(seed) + "'").code, 0);
  }
  // Without films: the frames alone, and the index has no part 1.
  ASSERT_EQ(Foam("simulate -q --cells 60 --seed 1 --steps 3 --no-films -o '" + dir + "/bare'").code, 0);
  EXPECT_TRUE(Exists(dir + "/bare/foam_000003.vtp"));
  EXPECT_FALSE(Exists(dir + "/bare/foam_films_000003.vtp"));
  EXPECT_EQ(Slurp(dir + "/bare/foam.pvd").find("part=\"1\""), std::string::npos);
  // One run as an ensemble on the step clock, one bin per step: the run's own scaling table.
  Result r = Foam("analyze '" + dir + "/run1/foam.pvd' --ensemble --clock step -o '" + dir + "/one'");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(Foam("analyze -q '" + dir + "/run1/foam.pvd' -o '" + dir + "/single'").code, 0);
  const auto one = ReadCSVRows(dir + "/one/ensemble.csv");
  const auto single = ReadCSVRows(dir + "/single/scaling.csv");
  ASSERT_EQ(one.size(), single.size());
  ASSERT_EQ(one.size(), 13u);
  for (std::size_t k = 0; k < one.size(); ++k)
  {
    for (const char* q : { "time", "cells", "mean_area", "mu2", "p5", "p6" })
    {
      EXPECT_EQ(std::stod(one[k].at(q)), std::stod(single[k].at(q))) << q << " at row " << k;
    }
    EXPECT_EQ(one[k].at("mu2_error"), "nan");
    EXPECT_EQ(one[k].at("runs"), "1");
  }
  // Three runs from a manifest (relative paths, a comment), and the same given as arguments.
  {
    std::ofstream m(dir + "/runs.txt");
    m << "# three seeds\nrun1/foam.pvd\n\nrun2/foam.pvd  # the second\n" << dir << "/run3/foam.pvd\n";
  }
  r = Foam("analyze --manifest '" + dir + "/runs.txt' --bins 4 -o '" + dir + "/three'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ensemble of 3 series on the clock area-ratio"), std::string::npos) << r.out;
  ASSERT_EQ(Foam("analyze -q '" + dir + "/run1/foam.pvd' '" + dir + "/run2/foam.pvd' '" + dir +
    "/run3/foam.pvd' --bins 4 -o '" + dir + "/args'").code, 0);
  EXPECT_EQ(Slurp(dir + "/three/ensemble.csv"), Slurp(dir + "/args/ensemble.csv"));
  const auto three = ReadCSVRows(dir + "/three/ensemble.csv");
  ASSERT_GE(three.size(), 2u);
  EXPECT_EQ(three.front().at("runs"), "3");
  for (const auto& row : three)
  {
    // A bin's runs have their frames inside it (a free cluster's <A> first shrinks a little).
    EXPECT_LE(std::stod(row.at("clock_low")), std::stod(row.at("clock")));
    EXPECT_LE(std::stod(row.at("clock")), std::stod(row.at("clock_high")));
  }
  EXPECT_GT(std::stod(three.front().at("mu2_error")), 0.0);
  // f(A/<A>) of every row: the same bins in each, a density (integrates to 1 over the bins).
  const auto area = ReadCSVRows(dir + "/three/ensemble-area.csv");
  ASSERT_FALSE(area.empty());
  ASSERT_EQ(area.size() % three.size(), 0u);
  const std::size_t bins = area.size() / three.size();
  for (std::size_t k = 0; k < three.size(); ++k)
  {
    double integral = 0.0;
    for (std::size_t i = 0; i < bins; ++i)
    {
      const auto& a = area[k * bins + i];
      EXPECT_EQ(std::stod(a.at("row")), double(k));
      EXPECT_GE(std::stod(a.at("f")), 0.0);
      const double high = std::stod(a.at("x_high"));
      integral += std::stod(a.at("f")) * ((std::isfinite(high) ? high : 2.0 * std::stod(a.at("x")) -
        std::stod(a.at("x_low"))) - std::stod(a.at("x_low")));
    }
    EXPECT_NEAR(integral, 1.0, 1e-9) << "row " << k;
    EXPECT_TRUE(std::isfinite(std::stod(three[k].at("lewis_slope")))) << "row " << k;
  }
  const auto summary = ReadCSVRows(dir + "/three/ensemble-summary.csv");
  bool slope = false, window = false;
  for (const auto& row : summary)
  {
    if (row.at("quantity") == "vonneumann_slope")
    {
      slope = true;
      EXPECT_EQ(row.at("cells"), "3");
    }
    if (row.at("quantity") == "window_found")
    {
      window = true;
      // Four bins, and errors from three runs: no window.
      EXPECT_EQ(row.at("value"), "0");
      EXPECT_NE(row.at("note").find("no scaling window: "), std::string::npos) << row.at("note");
    }
  }
  EXPECT_TRUE(slope);
  EXPECT_TRUE(window);
  EXPECT_NE(r.out.find("no scaling window"), std::string::npos) << r.out;
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0)
  {
    ASSERT_EQ(Foam("analyze -q --manifest '" + dir + "/runs.txt' -o '" + dir + "/p' --plots '" + dir +
      "/p/plots'").code, 0);
    for (const char* f : { "mu2.png", "mean-area.png" })
    {
      EXPECT_EQ(Slurp(dir + "/p/plots/" + f).substr(1, 3), "PNG") << f;
    }
  }
  // Bad ensembles: one line, exit 2, no output folder.
  const std::string bad = Temp("ensemble-bad");
  for (const std::string& args : std::vector<std::string>{ "--clock fortnight '" + dir + "/run1/foam.pvd' --ensemble",
         "'" + dir + "/run1/foam.pvd' '" + dir + "/run1/foam_000000.vtp'", "--manifest /nonexistent.txt",
         "--bins -1 '" + dir + "/run1/foam.pvd' '" + dir + "/run2/foam.pvd'",
         "--clock step '" + dir + "/run1/foam.pvd'", "--manifest '" + dir + "/runs.txt' --gamma 2" })
  {
    const Result b = Foam("analyze " + args + " -o '" + bad + "'");
    EXPECT_EQ(b.code, 2) << args;
    EXPECT_EQ(Lines(b.err), 1) << args << ": " << b.err;
    EXPECT_FALSE(Exists(bad)) << args;
  }
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

// ---- foam render ------------------------------------------------------------------------------

TEST(FoamApp, RenderAFrameAndASeries)
{
  const std::string data = std::string(FOAMVTK_DATA_DIR) + "/Analysis/";
  const std::string dir = Temp("render");
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  Result r = Foam("render '" + data + "relaxed.vtp' -o '" + dir + "' --color-by Sides --width 300");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Slurp(dir + "/relaxed.png").substr(1, 3), "PNG");
  EXPECT_NE(Slurp(dir + "/relaxed.svg").find("<svg"), std::string::npos);
  // A series: consecutive frame numbers (as video tools want) and the index of steps and times.
  r = Foam("render -q '" + data + "series/series.pvd' -o '" + dir + "' --name movie --format png");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int k = 0; k < 7; ++k)
  {
    char name[64];
    std::snprintf(name, sizeof name, "/movie_%06d.png", k);
    EXPECT_TRUE(Exists(dir + name)) << name;
  }
  EXPECT_FALSE(Exists(dir + "/movie_000007.png"));
  EXPECT_FALSE(Exists(dir + "/movie_000000.svg"));
  const std::string index = Slurp(dir + "/movie_frames.csv");
  EXPECT_NE(index.find("6,12,12,movie_000006.png,"), std::string::npos) << index;
  // Bad input: one line, exit 2, no output.
  const std::string bad = Temp("render-bad");
  for (const std::string& args : std::vector<std::string>{ "/nonexistent.vtp",
         data + "relaxed.vtp --color-by Temperature", data + "relaxed.vtp --width 3",
         data + "relaxed.vtp --background red", data + "relaxed.vtp --range 2,1",
         data + "relaxed.vtp --format gif", data + "../Reader/bad-truncated.vtp", data + "cases.tsv" })
  {
    const Result b = Foam("render " + args + " -o '" + bad + "'");
    EXPECT_EQ(b.code, 2) << args;
    EXPECT_EQ(Lines(b.err), 1) << args << ": " << b.err;
    EXPECT_FALSE(Exists(bad)) << args;
  }
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}
