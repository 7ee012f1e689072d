#include "FoamEvolver.h"

#include "FoamGeometry.h"
#include "FoamText.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace foam
{

namespace
{
char Wrap(int offset)
{
  return offset == 0 ? '*' : (offset > 0 ? '+' : '-');
}
} // namespace

bool WriteEvolverDatafile(const Mesh& m, const std::string& path, std::string* error, bool quadratic)
{
  std::ostringstream out;
  out.precision(17);
  out << "// FoamVTK network: " << m.NumberOfCells() << " cells, " << BoundaryName(m.boundary)
      << "; total_energy is the total film length\n";
  out << "STRING\nSPACE_DIMENSION 2\n" << (quadratic ? "QUADRATIC\n" : "");
  out << "length_method_name \"circular_arc_length\"\n";
  out << "area_method_name \"circular_arc_area\"\n";
  if (m.IsPeriodic())
  {
    out << "TORUS_FILLED\nPERIODS\n" << m.lx << " 0\n0 " << m.ly << "\n";
  }
  out << "\nVERTICES\n";
  const Index nv = m.NumberOfJunctions();
  // Linear model: the films of a two-sided cell (a lens) are split at their arc's midpoint, or
  // its two chords would coincide and enclose nothing (Evolver: "constraint adjustment matrix
  // singular"). The second half of film e is edge NumberOfFilms() + e + 1.
  std::vector<char> split(m.NumberOfFilms(), 0);
  if (!quadratic)
  {
    for (Index f = 0; f < m.NumberOfFaces(); ++f)
    {
      if (!m.IsGhost(f) && m.Sides(f) == 2)
      {
        for (Index h : m.FaceHalfEdges(f))
        {
          split[Mesh::FilmOf(h)] = 1;
        }
      }
    }
  }
  for (Index v = 0; v < nv; ++v)
  {
    out << v + 1 << " " << m.junctions[v].pos.x << " " << m.junctions[v].pos.y << "\n";
  }
  // Each film's midpoint on its arc (unwrapped from its start junction, as Evolver places the
  // midpoint of a wrapping edge).
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Index h = 2 * e;
    if (std::abs(m.halfEdges[h].ox) > 1 || std::abs(m.halfEdges[h].oy) > 1)
    {
      return Fail(error, Cat("film ", e, " wraps more than once around the torus: Evolver's edges "
                                         "wrap at most once"));
    }
    if (!quadratic && !split[e])
    {
      continue;
    }
    const Vec2 a = m.junctions[m.Origin(h)].pos;
    const Vec2 mid = ArcPoint(a, a + m.Chord(h), m.bulges[e], 0.5);
    out << nv + e + 1 << " " << mid.x << " " << mid.y << "\n";
  }
  out << "\nEDGES\n";
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Index h = 2 * e;
    const Index end = split[e] ? nv + e : m.Dest(h);
    out << e + 1 << " " << m.Origin(h) + 1 << " " << end + 1;
    if (quadratic)
    {
      out << " " << nv + e + 1;
    }
    if (m.IsPeriodic())
    {
      // A split film wraps on its second half (its midpoint unwrapped from the start).
      out << " " << (split[e] ? '*' : Wrap(m.halfEdges[h].ox)) << " "
          << (split[e] ? '*' : Wrap(m.halfEdges[h].oy));
    }
    out << "\n";
  }
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    if (split[e])
    {
      const Index h = 2 * e;
      out << m.NumberOfFilms() + e + 1 << " " << nv + e + 1 << " " << m.Dest(h) + 1;
      if (m.IsPeriodic())
      {
        out << " " << Wrap(m.halfEdges[h].ox) << " " << Wrap(m.halfEdges[h].oy);
      }
      out << "\n";
    }
  }
  out << "\nFACES\n";
  int face = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    out << ++face;
    for (Index h : m.FaceHalfEdges(f))
    {
      const Index e = Mesh::FilmOf(h);
      const Index first = e + 1, second = m.NumberOfFilms() + e + 1;
      if (!split[e])
      {
        out << " " << ((h & 1) ? -first : first);
      }
      else if (h & 1)
      {
        out << " " << -second << " " << -first;
      }
      else
      {
        out << " " << first << " " << second;
      }
    }
    out << "\n";
  }
  out << "\nBODIES\n";
  face = 0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      ++face;
      out << face << " " << face << " VOLUME " << m.cells[f].targetArea << "\n";
    }
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp);
    file << out.str();
    if (!file.flush())
    {
      std::remove(tmp.c_str());
      return Fail(error, "cannot write " + path);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    return Fail(error, "cannot write " + path);
  }
  return true;
}

} // namespace foam
