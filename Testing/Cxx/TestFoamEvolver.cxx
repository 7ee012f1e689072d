// Against Surface Evolver: the same fixed-topology networks (60 random cells, free and periodic,
// from straight films) relaxed by Evolver in arc mode (Data/Evolver/make_reference.sh) and by both
// of our Newton solvers reach the same equilibrium: energy to 1e-10 relative, pressures to 1e-8
// gamma, junctions to 1e-8 (up to a rigid motion) and every film's arc length to 1e-8. The
// datafile Evolver read is our own export (foam export); its structure is checked on its own too.
#include "FoamEquilibrium.h"
#include "FoamEvolver.h"
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNetworkFile.h"
#include "FoamNewton.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace foam;

namespace
{

struct EvolverState
{
  double energy = 0.0;
  std::map<int, double> pressure; // body id -> pressure (outside 0)
  std::map<int, double> area;
  std::map<int, Vec2> vertex; // vertex id -> position
  std::map<int, double> edgeLength;
};

bool ReadEvolverState(const std::string& path, EvolverState& s)
{
  std::ifstream in(path);
  std::string line;
  bool energy = false;
  while (std::getline(in, line))
  {
    std::istringstream row(line);
    std::string key;
    int id = 0;
    row >> key;
    if (key == "ENERGY")
    {
      energy = static_cast<bool>(row >> s.energy);
    }
    else if (key == "BODY")
    {
      row >> id >> s.pressure[id] >> s.area[id];
    }
    else if (key == "VERTEX")
    {
      row >> id >> s.vertex[id].x >> s.vertex[id].y;
    }
    else if (key == "EDGE")
    {
      row >> id >> s.edgeLength[id];
    }
  }
  return energy && !s.pressure.empty() && !s.vertex.empty() && !s.edgeLength.empty();
}

struct EvolverCase
{
  std::string boundary;
  NewtonMethod method;
};

void PrintTo(const EvolverCase& c, std::ostream* os)
{
  *os << c.boundary << (c.method == NewtonMethod::SaddlePoint ? " saddle point" : " LM");
}

class AgainstEvolver : public ::testing::TestWithParam<EvolverCase>
{
};

TEST_P(AgainstEvolver, SameFixedTopologyEquilibrium)
{
  const EvolverCase& c = GetParam();
  const std::string dir = std::string(FOAMVTK_DATA_DIR) + "/Evolver/";
  Mesh m;
  std::string err;
  ASSERT_TRUE(ReadNetworkFile(dir + "straight-" + c.boundary + ".vtp", m, &err)) << err;
  ASSERT_EQ(m.IsPeriodic(), c.boundary == "periodic");
  EvolverState ev;
  ASSERT_TRUE(ReadEvolverState(dir + c.boundary + ".evolver.txt", ev)) << "unreadable reference";
  ASSERT_EQ(static_cast<Index>(ev.vertex.size()), m.NumberOfJunctions());
  ASSERT_EQ(static_cast<Index>(ev.edgeLength.size()), m.NumberOfFilms());
  ASSERT_EQ(static_cast<Index>(ev.pressure.size()), m.NumberOfCells());

  // Straight films, no T1 (the same topology as Evolver's), tolerances near rounding.
  NewtonOptions o = foamtest::Newton(100, 0.0, c.method);
  o.areaTolerance = 1e-12;
  o.angleTolerance = 1e-10;
  const EquilibriumReport r = RelaxNewton(m, o);
  ASSERT_TRUE(r.converged) << r.ToString();
  EXPECT_EQ(r.t1Flips, 0);
  EXPECT_TRUE(Validate(m).Ok()) << foamtest::Problems(Validate(m));

  // Energy: ours is 2 gamma L, Evolver's the length L at tension 1 (FOAM-PHYSICS.md).
  const double length = Measure(m, o).energy / (2.0 * o.gamma);
  EXPECT_NEAR(length / ev.energy, 1.0, 1e-10) << "ours " << length << ", Evolver " << ev.energy;

  // Pressures: p_i - p_ghost = 2 gamma p_Evolver; on a torus up to a constant (both means off).
  double ghost = 0.0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    ghost = m.IsGhost(f) ? m.cells[f].pressure : ghost;
  }
  std::vector<double> ours, theirs;
  int body = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      ours.push_back((m.cells[f].pressure - ghost) / (2.0 * o.gamma));
      theirs.push_back(ev.pressure.at(++body));
      EXPECT_NEAR(CellArea(m, f), ev.area.at(body), 1e-10 * ev.area.at(body)) << "cell " << f;
    }
  }
  double meanOurs = 0.0, meanTheirs = 0.0;
  if (m.IsPeriodic())
  {
    for (std::size_t i = 0; i < ours.size(); ++i)
    {
      meanOurs += ours[i] / ours.size();
      meanTheirs += theirs[i] / theirs.size();
    }
  }
  double worstPressure = 0.0; // in units of gamma
  for (std::size_t i = 0; i < ours.size(); ++i)
  {
    worstPressure = std::max(worstPressure,
      std::abs((ours[i] - meanOurs) - (theirs[i] - meanTheirs)) * 2.0);
  }
  EXPECT_LT(worstPressure, 1e-8) << "pressures differ by " << worstPressure << " gamma";

  // Junctions up to a rigid motion (on a torus a translation, modulo the periods).
  Mesh evolver = m;
  for (Index v = 0; v < m.NumberOfJunctions(); ++v)
  {
    evolver.junctions[v].pos = ev.vertex.at(static_cast<int>(v) + 1);
  }
  EXPECT_LT(foamtest::JunctionDistanceModuloRigidMotion(m, evolver), 1e-8);

  // Every film's arc length.
  double worstLength = 0.0;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 chord = m.Chord(2 * e);
    const double arc = ArcLength(m.bulges[e], std::hypot(chord.x, chord.y));
    worstLength = std::max(worstLength, std::abs(arc - ev.edgeLength.at(static_cast<int>(e) + 1)));
  }
  EXPECT_LT(worstLength, 1e-8) << "film lengths differ by " << worstLength;
  std::cout << c.boundary << ": " << r.sweeps << " iterations; energy ratio - 1 = "
            << length / ev.energy - 1.0 << ", pressures " << worstPressure << " gamma, lengths "
            << worstLength << "\n";
}

/** The datafile read back: vertices, edges (tail, head, torus wraps), faces, body volumes. */
struct Datafile
{
  bool periodic = false;
  Vec2 period;
  std::map<int, Vec2> vertex;
  std::map<int, std::array<int, 4>> edge; // tail, head, wrap x, wrap y
  std::vector<std::vector<int>> faces;
  std::vector<double> volumes;
};

Datafile ReadDatafile(const std::string& path)
{
  Datafile d;
  std::ifstream in(path);
  std::string line, section;
  while (std::getline(in, line))
  {
    std::istringstream row(line);
    std::string first;
    if (!(row >> first) || first.rfind("//", 0) == 0)
    {
      continue;
    }
    if (first == "TORUS_FILLED")
    {
      d.periodic = true;
    }
    else if (first == "PERIODS")
    {
      std::string a, b;
      std::getline(in, line);
      std::istringstream(line) >> d.period.x;
      std::getline(in, line);
      std::istringstream(line) >> a >> d.period.y;
    }
    else if (first == "VERTICES" || first == "EDGES" || first == "FACES" || first == "BODIES")
    {
      section = first;
    }
    else if (std::isdigit(static_cast<unsigned char>(first[0])) && !section.empty())
    {
      const int id = std::stoi(first);
      if (section == "VERTICES")
      {
        row >> d.vertex[id].x >> d.vertex[id].y;
      }
      else if (section == "EDGES")
      {
        std::array<int, 4> e{ 0, 0, 0, 0 };
        row >> e[0] >> e[1];
        std::vector<std::string> rest;
        for (std::string w; row >> w;)
        {
          rest.push_back(w);
        }
        if (d.periodic)
        {
          // Optional midpoint, then the two wraps.
          EXPECT_GE(rest.size(), 2u) << line;
          const std::string& wx = rest[rest.size() - 2];
          const std::string& wy = rest.back();
          e[2] = wx == "+" ? 1 : (wx == "-" ? -1 : 0);
          e[3] = wy == "+" ? 1 : (wy == "-" ? -1 : 0);
        }
        d.edge[id] = e;
      }
      else if (section == "FACES")
      {
        std::vector<int> f;
        for (int x; row >> x;)
        {
          f.push_back(x);
        }
        d.faces.push_back(f);
      }
      else
      {
        int face = 0;
        std::string volume;
        double v = 0.0;
        row >> face >> volume >> v;
        d.volumes.push_back(v);
      }
    }
  }
  return d;
}

/** Every face a closed loop of its edges (torus wraps included) whose chords enclose area. */
void ExpectConsistentDatafile(const Mesh& m, const std::string& path, bool quadratic)
{
  SCOPED_TRACE(path);
  const Datafile d = ReadDatafile(path);
  EXPECT_EQ(d.periodic, m.IsPeriodic());
  std::set<Index> lensFilms; // the films of two-sided cells (two lenses can share one)
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f) && m.Sides(f) == 2)
    {
      for (Index h : m.FaceHalfEdges(f))
      {
        lensFilms.insert(Mesh::FilmOf(h));
      }
    }
  }
  EXPECT_EQ(static_cast<Index>(d.edge.size()),
    m.NumberOfFilms() + (quadratic ? 0 : static_cast<Index>(lensFilms.size())));
  ASSERT_EQ(static_cast<Index>(d.faces.size()), m.NumberOfCells());
  ASSERT_EQ(d.volumes.size(), d.faces.size());
  Index face = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    EXPECT_DOUBLE_EQ(d.volumes[face], m.cells[f].targetArea);
    // Walk the loop: each edge starts where the previous one ended (after its wraps).
    const std::vector<int>& loop = d.faces[face++];
    Vec2 at = d.vertex.at(d.edge.at(std::abs(loop[0]))[loop[0] > 0 ? 0 : 1]);
    const Vec2 start = at;
    double area = 0.0;
    for (int signedEdge : loop)
    {
      const auto& e = d.edge.at(std::abs(signedEdge));
      const Vec2 shift = { e[2] * d.period.x, e[3] * d.period.y };
      const Vec2 tail = d.vertex.at(e[0]), head = d.vertex.at(e[1]) + shift;
      const Vec2 from = signedEdge > 0 ? tail : head, to = signedEdge > 0 ? head : tail;
      const Vec2 offset = at - from; // the loop's position relative to this edge's copy
      EXPECT_LT(std::hypot(offset.x - d.period.x * std::round(offset.x / std::max(d.period.x, 1e-300)),
                  offset.y - d.period.y * std::round(offset.y / std::max(d.period.y, 1e-300))),
        1e-12)
        << "face " << face << " is no chain at edge " << signedEdge;
      const Vec2 next = at + (to - from);
      area += 0.5 * Cross(at - start, next - start);
      at = next;
    }
    EXPECT_LT(std::hypot(at.x - start.x, at.y - start.y), 1e-9) << "face " << face << " open";
    if (!quadratic)
    {
      EXPECT_GT(area, 0.0) << "face " << face << ": its chords enclose nothing";
    }
  }
}

TEST(EvolverExport, DatafilesAreClosedCounterClockwiseLoops)
{
  // The reference networks, and a double bubble: two lenses, whose films the linear model
  // splits (otherwise each cell's two chords coincide and Evolver refuses the constraints).
  std::vector<std::pair<std::string, Mesh>> cases;
  std::string err;
  for (const std::string b : { "free", "periodic" })
  {
    Mesh m;
    ASSERT_TRUE(ReadNetworkFile(std::string(FOAMVTK_DATA_DIR) + "/Evolver/straight-" + b + ".vtp", m, &err)) << err;
    cases.emplace_back(b, m);
  }
  Mesh dbl;
  ASSERT_TRUE(MakeDoubleBubble(2.0, 1.0, 0.00025, dbl, &err)) << err;
  cases.emplace_back("double", dbl);
  for (const auto& [name, m] : cases)
  {
    for (bool quadratic : { true, false })
    {
      const std::string fe = std::string(FOAMVTK_TEST_OUTPUT_DIR) + "/export-" + name +
        (quadratic ? "-quadratic" : "-linear") + ".fe";
      ASSERT_TRUE(WriteEvolverDatafile(m, fe, &err, quadratic)) << err;
      ExpectConsistentDatafile(m, fe, quadratic);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Networks, AgainstEvolver,
  ::testing::Values(EvolverCase{ "free", NewtonMethod::SaddlePoint },
    EvolverCase{ "free", NewtonMethod::LevenbergMarquardt },
    EvolverCase{ "periodic", NewtonMethod::SaddlePoint },
    EvolverCase{ "periodic", NewtonMethod::LevenbergMarquardt }),
  [](const ::testing::TestParamInfo<EvolverCase>& p) {
    return p.param.boundary +
      (p.param.method == NewtonMethod::SaddlePoint ? "SaddlePoint" : "LevenbergMarquardt");
  });

} // namespace
