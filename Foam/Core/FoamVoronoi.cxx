#include "FoamVoronoi.h"

#include "FoamGeometry.h"
#include "FoamText.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_2.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_traits_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace foam
{

namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;

// Free Delaunay triangulation with the site index on vertices and a junction index on faces.
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Index, K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<Index, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using DT = CGAL::Delaunay_triangulation_2<K, Tds>;

// Periodic Delaunay triangulation, same infos.
using Gt = CGAL::Periodic_2_Delaunay_triangulation_traits_2<K>;
using PVb = CGAL::Triangulation_vertex_base_with_info_2<Index, Gt,
  CGAL::Periodic_2_triangulation_vertex_base_2<Gt>>;
using PFb = CGAL::Triangulation_face_base_with_info_2<Index, Gt,
  CGAL::Periodic_2_triangulation_face_base_2<Gt>>;
using PTds = CGAL::Triangulation_data_structure_2<PVb, PFb>;
using PDT = CGAL::Periodic_2_Delaunay_triangulation_2<Gt, PTds>;

inline int Ccw(int i) { return (i + 1) % 3; }
inline int Cw(int i) { return (i + 2) % 3; }

/** Circumcentre of a, b, c, computed relative to a (the caller fixes the order). */
Vec2 Circumcentre(Vec2 a, Vec2 b, Vec2 c)
{
  const Vec2 bp = b - a, cp = c - a;
  const double d = 2.0 * Cross(bp, cp);
  const double b2 = Dot(bp, bp), c2 = Dot(cp, cp);
  return { a.x + (cp.y * b2 - bp.y * c2) / d, a.y + (bp.x * c2 - cp.x * b2) / d };
}

/** The sorted site indices of a face: its identity, independent of CGAL's vertex order. */
template <typename FaceHandle>
std::array<Index, 3> FaceKey(FaceHandle f)
{
  std::array<Index, 3> k{ f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info() };
  std::sort(k.begin(), k.end());
  return k;
}

std::uint64_t PairKey(Index a, Index b, std::size_t n)
{
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return lo * n + hi;
}

bool Fail(std::string* error, const std::string& msg)
{
  if (error)
  {
    *error = msg;
  }
  return false;
}

bool FiniteSites(const std::vector<Vec2>& sites, std::string* error)
{
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    if (!std::isfinite(sites[i].x) || !std::isfinite(sites[i].y))
    {
      return Fail(error, Cat("site ", i, " has a non-finite position"));
    }
  }
  return true;
}

void BuildFree(const std::vector<Vec2>& sites, DT& dt)
{
  std::vector<std::pair<Point, Index>> pts;
  pts.reserve(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    pts.emplace_back(Point(sites[i].x, sites[i].y), static_cast<Index>(i));
  }
  dt.insert(pts.begin(), pts.end());
}

Vec2 FreeCircumcentre(const DT::Face_handle& f, const std::vector<Vec2>& sites)
{
  const auto k = FaceKey(f);
  return Circumcentre(sites[k[0]], sites[k[1]], sites[k[2]]);
}

/** Vertex handles by site index (duplicates are refused). */
template <typename Tri>
bool SiteHandles(const Tri& t, std::size_t n, std::vector<typename Tri::Vertex_handle>& out,
  std::string* error)
{
  out.assign(n, typename Tri::Vertex_handle());
  std::size_t count = 0;
  for (auto v = t.vertices_begin(); v != t.vertices_end(); ++v)
  {
    out[v->info()] = v;
    ++count;
  }
  if (count != n)
  {
    return Fail(error, Cat("two sites coincide (", n - count, " duplicate sites)"));
  }
  return true;
}
} // namespace

bool BuildFromCycles(Boundary boundary, double lx, double ly, const std::vector<Vec2>& junctions,
  const std::vector<std::vector<CycleEntry>>& cycles, double pressure, Mesh& out,
  std::string* error)
{
  MeshBuilder b(boundary, lx, ly);
  for (const Vec2& p : junctions)
  {
    b.AddJunction(p);
  }
  const bool periodic = boundary == Boundary::Periodic;
  auto image = [&](const CycleEntry& e, int& ix, int& iy) {
    const Vec2 d = e.pos - junctions[e.junction];
    ix = static_cast<int>(std::lround(d.x / lx));
    iy = static_cast<int>(std::lround(d.y / ly));
  };
  std::unordered_map<std::uint64_t, Index> open;
  open.reserve(junctions.size() * 2);
  std::vector<std::pair<Index, Index>> ends; // film -> (a, b) for checks
  std::vector<std::array<int, 2>> offsets;
  std::vector<Index> cycle;
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    const auto& cyc = cycles[c];
    cycle.clear();
    for (std::size_t k = 0; k < cyc.size(); ++k)
    {
      const CycleEntry& e0 = cyc[k];
      const CycleEntry& e1 = cyc[(k + 1) % cyc.size()];
      int ox = 0, oy = 0;
      if (periodic)
      {
        int ax, ay, bx, by;
        image(e0, ax, ay);
        image(e1, bx, by);
        ox = bx - ax;
        oy = by - ay;
      }
      auto it = open.find(e0.key);
      if (it != open.end())
      {
        const Index film = it->second;
        if (ends[film].first != e1.junction || ends[film].second != e0.junction ||
          offsets[film][0] != -ox || offsets[film][1] != -oy)
        {
          return Fail(error, Cat("cell ", c, ": film ", film, " does not run back along itself"));
        }
        cycle.push_back(2 * film + 1);
        open.erase(it);
      }
      else
      {
        const Index film = b.AddFilm(e0.junction, e1.junction, ox, oy, e0.bulge);
        ends.emplace_back(e0.junction, e1.junction);
        offsets.push_back({ ox, oy });
        cycle.push_back(2 * film);
        open.emplace(e0.key, film);
      }
    }
    b.AddCell(cycle, 1.0, pressure, static_cast<std::int64_t>(c));
  }
  b.SetGhostPressure(pressure);
  Mesh m;
  if (!b.Build(m, error))
  {
    return false;
  }
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    const double a = CellArea(m, f);
    if (!(a > 0.0))
    {
      return Fail(error, Cat("cell ", f, " has non-positive area ", a));
    }
    m.cells[f].targetArea = a;
  }
  out = std::move(m);
  return true;
}

bool FreeVoronoiCluster(const std::vector<Vec2>& sites, std::size_t numInside,
  double ghostPressure, Mesh& out, std::string* error)
{
  if (numInside < 2)
  {
    return Fail(error, "a free cluster needs at least 2 cells");
  }
  if (!FiniteSites(sites, error))
  {
    return false;
  }
  DT dt;
  BuildFree(sites, dt);
  std::vector<DT::Vertex_handle> vh;
  if (!SiteHandles(dt, sites.size(), vh, error))
  {
    return false;
  }
  const auto inside = [&](Index s) { return static_cast<std::size_t>(s) < numInside; };
  for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f)
  {
    f->info() = None;
  }
  std::vector<Vec2> junctions;
  std::vector<std::vector<CycleEntry>> cycles(numInside);
  std::uint64_t ghostKey = std::numeric_limits<std::uint64_t>::max();
  struct Step
  {
    DT::Face_handle face;
    Index other; // the site across the Delaunay edge to the next face
    bool junction;
  };
  std::vector<Step> ring;
  std::vector<Vec2> stretch;
  for (std::size_t i = 0; i < numInside; ++i)
  {
    const DT::Vertex_handle v = vh[i];
    // The incident faces, counter-clockwise around v.
    ring.clear();
    DT::Face_handle f0 = v->face();
    DT::Face_handle f = f0;
    do
    {
      if (dt.is_infinite(f))
      {
        return Fail(error, Cat("site ", i, " of the cluster lies on the convex hull of the sites"));
      }
      const int iv = f->index(v);
      int in = 0;
      for (int k = 0; k < 3; ++k)
      {
        in += inside(f->vertex(k)->info()) ? 1 : 0;
      }
      ring.push_back({ f, f->vertex(Cw(iv))->info(), in >= 2 });
      f = f->neighbor(Ccw(iv));
    } while (f != f0);
    // Start at the junction face with the smallest key.
    std::size_t start = ring.size();
    for (std::size_t k = 0; k < ring.size(); ++k)
    {
      if (ring[k].junction && (start == ring.size() || FaceKey(ring[k].face) < FaceKey(ring[start].face)))
      {
        start = k;
      }
    }
    if (start == ring.size())
    {
      return Fail(error, Cat("cell ", i, " has no neighbour inside the cluster"));
    }
    std::rotate(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(start), ring.end());
    auto junctionOf = [&](const DT::Face_handle& face) {
      if (face->info() == None)
      {
        face->info() = static_cast<Index>(junctions.size());
        junctions.push_back(FreeCircumcentre(face, sites));
      }
      return face->info();
    };
    auto& cyc = cycles[i];
    std::size_t k = 0;
    while (k < ring.size())
    {
      const Index a = junctionOf(ring[k].face);
      if (inside(ring[k].other))
      {
        cyc.push_back({ a, {}, PairKey(static_cast<Index>(i), ring[k].other, sites.size()), 0.0 });
        ++k;
        continue;
      }
      // A run of films towards outside sites: one film to the next junction face.
      stretch.clear();
      stretch.push_back(junctions[a]);
      std::size_t m = k + 1;
      while (m < ring.size() && !ring[m].junction)
      {
        stretch.push_back(FreeCircumcentre(ring[m].face, sites));
        ++m;
      }
      const std::size_t endIndex = m % ring.size();
      const Vec2 b = FreeCircumcentre(ring[endIndex].face, sites);
      stretch.push_back(b);
      const Vec2 chord = b - junctions[a];
      const double L = std::hypot(chord.x, chord.y);
      double bulge = 0.0;
      if (stretch.size() > 2)
      {
        const double area = PolygonArea(stretch);
        if (std::abs(area) > 1e-14 * L * L)
        {
          bulge = BulgeForSegmentArea(area, L);
        }
      }
      cyc.push_back({ a, {}, ghostKey--, bulge });
      k = m;
    }
  }
  return BuildFromCycles(Boundary::Free, 0.0, 0.0, junctions, cycles, ghostPressure, out, error);
}

bool FreeLloydStep(std::vector<Vec2>& sites, std::size_t numInside, std::string* error)
{
  if (!FiniteSites(sites, error))
  {
    return false;
  }
  DT dt;
  BuildFree(sites, dt);
  std::vector<DT::Vertex_handle> vh;
  if (!SiteHandles(dt, sites.size(), vh, error))
  {
    return false;
  }
  std::vector<Vec2> next(sites.begin(), sites.begin() + static_cast<std::ptrdiff_t>(numInside));
  std::vector<Vec2> poly;
  for (std::size_t i = 0; i < numInside; ++i)
  {
    poly.clear();
    const DT::Vertex_handle v = vh[i];
    DT::Face_handle f0 = v->face();
    DT::Face_handle f = f0;
    do
    {
      if (dt.is_infinite(f))
      {
        return Fail(error, Cat("site ", i, " of the cluster lies on the convex hull of the sites"));
      }
      poly.push_back(FreeCircumcentre(f, sites) - sites[i]);
      f = f->neighbor(Ccw(f->index(v)));
    } while (f != f0);
    double a = 0.0, cx = 0.0, cy = 0.0;
    for (std::size_t k = 0; k < poly.size(); ++k)
    {
      const Vec2 p = poly[k], q = poly[(k + 1) % poly.size()];
      const double c = Cross(p, q);
      a += c;
      cx += (p.x + q.x) * c;
      cy += (p.y + q.y) * c;
    }
    next[i] = sites[i] + Vec2{ cx / (3.0 * a), cy / (3.0 * a) };
  }
  std::copy(next.begin(), next.end(), sites.begin());
  return true;
}

namespace
{
/** A periodic triangulation in the 1-sheeted covering, or a status why not. */
PeriodicStatus BuildPeriodic(const std::vector<Vec2>& sites, double L, PDT& pdt,
  std::vector<PDT::Vertex_handle>& vh, std::string* error)
{
  if (!FiniteSites(sites, error))
  {
    return PeriodicStatus::Invalid;
  }
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    if (sites[i].x < 0.0 || sites[i].x >= L || sites[i].y < 0.0 || sites[i].y >= L)
    {
      Fail(error, Cat("site ", i, " lies outside the periodic square"));
      return PeriodicStatus::Invalid;
    }
  }
  std::vector<std::pair<Point, Index>> pts;
  pts.reserve(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    pts.emplace_back(Point(sites[i].x, sites[i].y), static_cast<Index>(i));
  }
  pdt.insert(pts.begin(), pts.end(), true);
  if (!pdt.is_1_cover())
  {
    Fail(error, "the periodic Delaunay triangulation is not a simplicial complex on the torus");
    return PeriodicStatus::NotSimplicial;
  }
  if (!SiteHandles(pdt, sites.size(), vh, error))
  {
    return PeriodicStatus::Invalid;
  }
  return PeriodicStatus::Ok;
}

struct PeriodicCorner
{
  Vec2 canonical; ///< circumcentre wrapped into [0,L)^2
  int wx, wy;     ///< its lattice image in the frame of the face's smallest site
};

/** Circumcentre of face f, from its sites in sorted order, and the image data to unwrap it. */
PeriodicCorner PeriodicCircumcentre(
  const PDT& pdt, const PDT::Face_handle& f, const std::vector<Vec2>& sites, double L,
  std::array<int, 3>& order, std::array<PDT::Offset, 3>& off)
{
  for (int k = 0; k < 3; ++k)
  {
    off[k] = pdt.periodic_point(f, k).second;
    order[k] = k;
  }
  std::sort(order.begin(), order.end(),
    [&](int a, int b) { return f->vertex(a)->info() < f->vertex(b)->info(); });
  const int a = order[0], b = order[1], c = order[2];
  auto at = [&](int k) {
    const Vec2 p = sites[f->vertex(k)->info()];
    return Vec2{ p.x + (off[k].x() - off[a].x()) * L, p.y + (off[k].y() - off[a].y()) * L };
  };
  const Vec2 cc = Circumcentre(at(a), at(b), at(c));
  PeriodicCorner out;
  out.wx = static_cast<int>(std::floor(cc.x / L));
  out.wy = static_cast<int>(std::floor(cc.y / L));
  out.canonical = { cc.x - out.wx * L, cc.y - out.wy * L };
  // Rounding can leave a coordinate at exactly L or just below 0.
  if (out.canonical.x >= L)
  {
    out.canonical.x -= L;
    ++out.wx;
  }
  if (out.canonical.x < 0.0)
  {
    out.canonical.x += L;
    --out.wx;
  }
  if (out.canonical.y >= L)
  {
    out.canonical.y -= L;
    ++out.wy;
  }
  if (out.canonical.y < 0.0)
  {
    out.canonical.y += L;
    --out.wy;
  }
  if (out.canonical.x >= L)
  {
    out.canonical.x = 0.0;
  }
  if (out.canonical.y >= L)
  {
    out.canonical.y = 0.0;
  }
  return out;
}

/** Position of the circumcentre of f in the frame where the site at index iv of f is canonical. */
Vec2 CornerInFrame(const PeriodicCorner& c, const std::array<int, 3>& order,
  const std::array<PDT::Offset, 3>& off, int iv, double L)
{
  const int a = order[0];
  const int ix = c.wx + off[a].x() - off[iv].x();
  const int iy = c.wy + off[a].y() - off[iv].y();
  return { c.canonical.x + ix * L, c.canonical.y + iy * L };
}
} // namespace

PeriodicStatus PeriodicVoronoi(
  const std::vector<Vec2>& sites, double L, Mesh& out, std::string* error)
{
  if (sites.size() < 3)
  {
    Fail(error, "a periodic network needs at least 3 cells");
    return PeriodicStatus::Invalid;
  }
  PDT pdt(Gt::Iso_rectangle_2(0.0, 0.0, L, L));
  std::vector<PDT::Vertex_handle> vh;
  const PeriodicStatus st = BuildPeriodic(sites, L, pdt, vh, error);
  if (st != PeriodicStatus::Ok)
  {
    return st;
  }
  for (auto f = pdt.faces_begin(); f != pdt.faces_end(); ++f)
  {
    f->info() = None;
  }
  std::vector<Vec2> junctions;
  std::vector<PeriodicCorner> corners;
  std::vector<std::vector<CycleEntry>> cycles(sites.size());
  std::vector<PDT::Face_handle> ring;
  std::array<int, 3> order;
  std::array<PDT::Offset, 3> off;
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    const PDT::Vertex_handle v = vh[i];
    ring.clear();
    PDT::Face_handle f0 = v->face();
    PDT::Face_handle f = f0;
    std::size_t start = 0;
    do
    {
      if (!ring.empty() && FaceKey(f) < FaceKey(ring[start]))
      {
        start = ring.size();
      }
      ring.push_back(f);
      f = f->neighbor(Ccw(f->index(v)));
    } while (f != f0);
    std::rotate(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(start), ring.end());
    auto& cyc = cycles[i];
    for (const PDT::Face_handle& face : ring)
    {
      const int iv = face->index(v);
      const PeriodicCorner c = PeriodicCircumcentre(pdt, face, sites, L, order, off);
      if (face->info() == None)
      {
        face->info() = static_cast<Index>(junctions.size());
        junctions.push_back(c.canonical);
      }
      const Index other = face->vertex(Cw(iv))->info();
      cyc.push_back({ face->info(), CornerInFrame(c, order, off, iv, L),
        PairKey(static_cast<Index>(i), other, sites.size()), 0.0 });
    }
  }
  if (!BuildFromCycles(Boundary::Periodic, L, L, junctions, cycles, 1.0, out, error))
  {
    return PeriodicStatus::Invalid;
  }
  return PeriodicStatus::Ok;
}

PeriodicStatus PeriodicLloydStep(std::vector<Vec2>& sites, double L, std::string* error)
{
  PDT pdt(Gt::Iso_rectangle_2(0.0, 0.0, L, L));
  std::vector<PDT::Vertex_handle> vh;
  const PeriodicStatus st = BuildPeriodic(sites, L, pdt, vh, error);
  if (st != PeriodicStatus::Ok)
  {
    return st;
  }
  std::vector<Vec2> next(sites.size());
  std::array<int, 3> order;
  std::array<PDT::Offset, 3> off;
  std::vector<Vec2> poly;
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    poly.clear();
    const PDT::Vertex_handle v = vh[i];
    PDT::Face_handle f0 = v->face();
    PDT::Face_handle f = f0;
    do
    {
      const int iv = f->index(v);
      const PeriodicCorner c = PeriodicCircumcentre(pdt, f, sites, L, order, off);
      poly.push_back(CornerInFrame(c, order, off, iv, L) - sites[i]);
      f = f->neighbor(Ccw(iv));
    } while (f != f0);
    double a = 0.0, cx = 0.0, cy = 0.0;
    for (std::size_t k = 0; k < poly.size(); ++k)
    {
      const Vec2 p = poly[k], q = poly[(k + 1) % poly.size()];
      const double c = Cross(p, q);
      a += c;
      cx += (p.x + q.x) * c;
      cy += (p.y + q.y) * c;
    }
    Vec2 s = sites[i] + Vec2{ cx / (3.0 * a), cy / (3.0 * a) };
    s.x -= std::floor(s.x / L) * L;
    s.y -= std::floor(s.y / L) * L;
    if (s.x >= L)
    {
      s.x = 0.0;
    }
    if (s.y >= L)
    {
      s.y = 0.0;
    }
    next[i] = s;
  }
  sites = std::move(next);
  return PeriodicStatus::Ok;
}

} // namespace foam
