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
#include <cstring>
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
    if (v->info() < 0 || static_cast<std::size_t>(v->info()) >= n)
    {
      return Fail(error, "a vertex of the triangulation matches no site");
    }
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
  b.Reserve(junctions.size(), junctions.size() * 3 / 2 + 1, cycles.size());
  for (const Vec2& p : junctions)
  {
    b.AddJunction(p);
  }
  const bool periodic = boundary == Boundary::Periodic;
  // Slots: one per (cell, entry). Films pair the two slots of equal key (sorting, not hashing:
  // it is faster at a million cells and needs no per-entry allocation).
  std::vector<std::size_t> first(cycles.size() + 1, 0);
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    first[c + 1] = first[c] + cycles[c].size();
  }
  const std::size_t slots = first.back();
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(slots);
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    for (std::size_t k = 0; k < cycles[c].size(); ++k)
    {
      keys[first[c] + k] = { cycles[c][k].key, first[c] + k };
    }
  }
  std::sort(keys.begin(), keys.end());
  constexpr std::size_t Alone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> partner(slots, Alone);
  for (std::size_t i = 0; i < slots;)
  {
    std::size_t j = i + 1;
    while (j < slots && keys[j].first == keys[i].first)
    {
      ++j;
    }
    if (j - i > 2)
    {
      return Fail(error, Cat("a film is claimed by ", j - i, " cells"));
    }
    if (j - i == 2)
    {
      partner[keys[i].second] = keys[i + 1].second;
      partner[keys[i + 1].second] = keys[i].second;
    }
    i = j;
  }
  keys.clear();
  keys.shrink_to_fit();
  auto image = [&](const CycleEntry& e, int& ix, int& iy) {
    const Vec2 d = e.pos - junctions[e.junction];
    ix = static_cast<int>(std::lround(d.x / lx));
    iy = static_cast<int>(std::lround(d.y / ly));
  };
  auto offsetOf = [&](const CycleEntry& e0, const CycleEntry& e1, int& ox, int& oy) {
    ox = oy = 0;
    if (periodic)
    {
      int ax, ay, bx, by;
      image(e0, ax, ay);
      image(e1, bx, by);
      ox = bx - ax;
      oy = by - ay;
    }
  };
  std::vector<Index> halfEdgeOf(slots, None);
  std::vector<std::size_t> cellOf(slots);
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    for (std::size_t k = 0; k < cycles[c].size(); ++k)
    {
      cellOf[first[c] + k] = c;
    }
  }
  auto entry = [&](std::size_t slot) -> const CycleEntry& {
    return cycles[cellOf[slot]][slot - first[cellOf[slot]]];
  };
  auto after = [&](std::size_t slot) -> const CycleEntry& {
    const std::size_t c = cellOf[slot];
    const std::size_t k = slot - first[c];
    return cycles[c][(k + 1) % cycles[c].size()];
  };
  std::vector<Index> cycle;
  for (std::size_t c = 0; c < cycles.size(); ++c)
  {
    cycle.clear();
    for (std::size_t k = 0; k < cycles[c].size(); ++k)
    {
      const std::size_t s = first[c] + k;
      if (halfEdgeOf[s] == None)
      {
        const CycleEntry& e0 = entry(s);
        const CycleEntry& e1 = after(s);
        int ox, oy;
        offsetOf(e0, e1, ox, oy);
        const Index film = b.AddFilm(e0.junction, e1.junction, ox, oy, e0.bulge);
        halfEdgeOf[s] = 2 * film;
        const std::size_t p = partner[s];
        if (p != Alone)
        {
          // The partner must run back along the same film.
          const CycleEntry& f0 = entry(p);
          const CycleEntry& f1 = after(p);
          int px, py;
          offsetOf(f0, f1, px, py);
          if (f0.junction != e1.junction || f1.junction != e0.junction || px != -ox || py != -oy)
          {
            return Fail(error, Cat("cell ", c, ": film ", film, " does not run back along itself"));
          }
          halfEdgeOf[p] = 2 * film + 1;
        }
      }
      cycle.push_back(halfEdgeOf[s]);
    }
    b.AddCell(cycle, 1.0, pressure, static_cast<std::int64_t>(c));
  }
  b.SetGhostPressure(pressure);
  Mesh m;
  if (!b.Build(m, error))
  {
    return false;
  }
  const Index bad = SetTargetAreasToAreas(m);
  if (bad != None)
  {
    return Fail(error, Cat("cell ", bad, " has non-positive area ", CellArea(m, bad)));
  }
  out = std::move(m);
  return true;
}

bool FreeVoronoiCluster(const std::vector<Vec2>& sites, std::size_t numInside,
  double ghostPressure, Mesh& out, std::string* error, double maxBulge)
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
      const double L = Norm(chord);
      double bulge = 0.0;
      if (stretch.size() > 2)
      {
        const double area = PolygonArea(stretch);
        if (std::abs(area) > 1e-14 * L * L)
        {
          bulge = std::clamp(BulgeForSegmentArea(area, L), -maxBulge, maxBulge);
        }
      }
      cyc.push_back({ a, {}, ghostKey--, bulge });
      k = m;
    }
  }
  return BuildFromCycles(Boundary::Free, 0.0, 0.0, junctions, cycles, ghostPressure, out, error);
}

namespace
{
/** One face around a site, in the frame where that site sits at offset (0,0). */
struct RingFace
{
  std::array<Index, 3> site; ///< counter-clockwise
  std::array<int, 3> ox, oy; ///< lattice offsets of the three sites
  int self;                  ///< which of the three is the centre site
  std::int64_t token = -1;   ///< an index unique to the periodic face, when the source has one
};

int Clamp2(int o)
{
  return std::max(-2, std::min(2, o));
}

/** 128-bit identity of a periodic face: its sites sorted, offsets relative to the first. */
struct FaceId
{
  std::uint64_t hi, lo;
  bool operator==(const FaceId& o) const { return hi == o.hi && lo == o.lo; }
  bool operator<(const FaceId& o) const { return hi < o.hi || (hi == o.hi && lo < o.lo); }
};
struct FaceIdHash
{
  std::size_t operator()(const FaceId& k) const
  {
    return std::hash<std::uint64_t>()(k.hi * 0x9e3779b97f4a7c15ull ^ k.lo);
  }
};

/** The face sorted by (site, offset), with the offsets made relative to the first vertex. */
struct SortedFace
{
  std::array<int, 3> order; ///< indices into RingFace, sorted
  FaceId id;
};

SortedFace Sort(const RingFace& f)
{
  SortedFace out;
  out.order = { 0, 1, 2 };
  std::sort(out.order.begin(), out.order.end(), [&](int a, int b) {
    return std::tie(f.site[a], f.ox[a], f.oy[a]) < std::tie(f.site[b], f.ox[b], f.oy[b]);
  });
  const int a = out.order[0], b = out.order[1], c = out.order[2];
  auto code = [](int o) { return static_cast<std::uint64_t>(Clamp2(o) + 2); };
  out.id.hi = static_cast<std::uint64_t>(f.site[a]) << 32 | static_cast<std::uint64_t>(f.site[b]);
  out.id.lo = static_cast<std::uint64_t>(f.site[c]) << 32 | code(f.ox[b] - f.ox[a]) << 9 |
    code(f.oy[b] - f.oy[a]) << 6 | code(f.ox[c] - f.ox[a]) << 3 | code(f.oy[c] - f.oy[a]);
  return out;
}

/** Key of the film between site i (offset 0) and site j at offset (ox, oy). */
std::uint64_t FilmKey(Index i, Index j, int ox, int oy)
{
  if (j < i || (j == i && std::make_pair(ox, oy) < std::make_pair(-ox, -oy)))
  {
    std::swap(i, j);
    ox = -ox;
    oy = -oy;
  }
  return static_cast<std::uint64_t>(i) << 38 | static_cast<std::uint64_t>(j) << 12 |
    static_cast<std::uint64_t>(Clamp2(ox) + 2) << 3 | static_cast<std::uint64_t>(Clamp2(oy) + 2);
}

/** Circumcentre of a ring face wrapped into [0,L)^2, and its unwrapped image in the ring's frame. */
struct Corner
{
  Vec2 canonical;
  Vec2 inFrame;
};

double Wrap(double x, double L)
{
  double w = x - std::floor(x / L) * L;
  if (w >= L)
  {
    w -= L;
  }
  if (w < 0.0)
  {
    w += L;
  }
  return w >= L ? 0.0 : w;
}

Corner RingCorner(const RingFace& f, const SortedFace& sf, const std::vector<Vec2>& sites, double L)
{
  const int a = sf.order[0];
  auto at = [&](int k) {
    const Vec2 p = sites[f.site[k]];
    return Vec2{ p.x + (f.ox[k] - f.ox[a]) * L, p.y + (f.oy[k] - f.oy[a]) * L };
  };
  // From the sorted sites, relative to the first: the same bits from every ring it appears in.
  const Vec2 cc = Circumcentre(at(sf.order[0]), at(sf.order[1]), at(sf.order[2]));
  Corner out;
  out.canonical = { Wrap(cc.x, L), Wrap(cc.y, L) };
  const double ix = std::round((cc.x - out.canonical.x) / L) + f.ox[a];
  const double iy = std::round((cc.y - out.canonical.y) / L) + f.oy[a];
  out.inFrame = { out.canonical.x + ix * L, out.canonical.y + iy * L };
  return out;
}

template <typename Visit>
bool RingsFromPeriodicTriangulation(
  const std::vector<Vec2>& sites, double L, bool& simplicial, Visit visit, std::string* error)
{
  simplicial = false;
  PDT pdt(Gt::Iso_rectangle_2(0.0, 0.0, L, L));
  // Inserting bare points is much faster than points with infos (CGAL's spatial sort of pairs);
  // the site indices are then found from the coordinates' bits.
  std::vector<Point> pts;
  pts.reserve(sites.size());
  for (const Vec2& p : sites)
  {
    pts.emplace_back(p.x, p.y);
  }
  pdt.insert(pts.begin(), pts.end(), true);
  {
    auto bits = [](double x, double y) {
      std::uint64_t a, b;
      std::memcpy(&a, &x, sizeof a);
      std::memcpy(&b, &y, sizeof b);
      return a * 0x9e3779b97f4a7c15ull ^ (b + 0x7f4a7c159e3779b9ull);
    };
    std::unordered_multimap<std::uint64_t, Index> byBits;
    byBits.reserve(sites.size());
    for (std::size_t i = 0; i < sites.size(); ++i)
    {
      byBits.emplace(bits(sites[i].x, sites[i].y), static_cast<Index>(i));
    }
    for (auto v = pdt.vertices_begin(); v != pdt.vertices_end(); ++v)
    {
      const double x = v->point().x(), y = v->point().y();
      v->info() = None;
      auto range = byBits.equal_range(bits(x, y));
      for (auto it = range.first; it != range.second; ++it)
      {
        if (sites[it->second].x == x && sites[it->second].y == y)
        {
          v->info() = it->second;
          break;
        }
      }
    }
  }
  if (!pdt.is_1_cover())
  {
    return true; // the caller falls back to the replicated triangulation
  }
  simplicial = true;
  std::vector<PDT::Vertex_handle> vh;
  if (!SiteHandles(pdt, sites.size(), vh, error))
  {
    return false;
  }
  Index faces = 0;
  for (auto f = pdt.faces_begin(); f != pdt.faces_end(); ++f)
  {
    f->info() = faces++; // a token per face (not an order: junctions are numbered by the rings)
  }
  std::vector<RingFace> ring;
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    const PDT::Vertex_handle v = vh[i];
    ring.clear();
    PDT::Face_handle f0 = v->face();
    PDT::Face_handle f = f0;
    do
    {
      const int iv = f->index(v);
      const PDT::Offset ov = pdt.periodic_point(f, iv).second;
      RingFace r;
      for (int k = 0; k < 3; ++k)
      {
        const PDT::Offset o = pdt.periodic_point(f, k).second;
        r.site[k] = f->vertex(k)->info();
        r.ox[k] = o.x() - ov.x();
        r.oy[k] = o.y() - ov.y();
      }
      r.self = iv;
      r.token = f->info();
      ring.push_back(r);
      f = f->neighbor(Ccw(iv));
    } while (f != f0);
    visit(static_cast<Index>(i), ring);
  }
  return true;
}

/** Fallback for small site sets: a plane Delaunay triangulation of 5 x 5 copies of the sites. */
template <typename Visit>
bool RingsFromReplicatedTriangulation(
  const std::vector<Vec2>& sites, double L, Visit visit, std::string* error)
{
  const Index n = static_cast<Index>(sites.size());
  std::vector<std::pair<Point, Index>> pts;
  pts.reserve(25 * sites.size());
  for (int cy = -2; cy <= 2; ++cy)
  {
    for (int cx = -2; cx <= 2; ++cx)
    {
      const Index copy = (cy + 2) * 5 + (cx + 2);
      for (Index i = 0; i < n; ++i)
      {
        pts.emplace_back(Point(sites[i].x + cx * L, sites[i].y + cy * L), copy * n + i);
      }
    }
  }
  DT dt;
  dt.insert(pts.begin(), pts.end());
  if (dt.number_of_vertices() != pts.size())
  {
    return Fail(error, "two sites coincide");
  }
  std::vector<DT::Vertex_handle> centre(sites.size());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
  {
    if (v->info() / n == 12)
    {
      centre[v->info() % n] = v;
    }
  }
  std::vector<RingFace> ring;
  for (Index i = 0; i < n; ++i)
  {
    const DT::Vertex_handle v = centre[i];
    ring.clear();
    DT::Face_handle f0 = v->face();
    DT::Face_handle f = f0;
    do
    {
      if (dt.is_infinite(f))
      {
        return Fail(error, "the replicated triangulation is too small");
      }
      const int iv = f->index(v);
      RingFace r;
      for (int k = 0; k < 3; ++k)
      {
        const Index info = f->vertex(k)->info();
        r.site[k] = info % n;
        r.ox[k] = (info / n) % 5 - 2;
        r.oy[k] = (info / n) / 5 - 2;
      }
      r.self = iv;
      ring.push_back(r);
      f = f->neighbor(Ccw(iv));
    } while (f != f0);
    visit(i, ring);
  }
  return true;
}

bool CheckPeriodicSites(const std::vector<Vec2>& sites, double L, std::string* error)
{
  if (!FiniteSites(sites, error))
  {
    return false;
  }
  for (std::size_t i = 0; i < sites.size(); ++i)
  {
    if (sites[i].x < 0.0 || sites[i].x >= L || sites[i].y < 0.0 || sites[i].y >= L)
    {
      return Fail(error, Cat("site ", i, " lies outside the periodic square"));
    }
  }
  return true;
}

template <typename Visit>
bool PeriodicRings(const std::vector<Vec2>& sites, double L, Visit visit, std::string* error)
{
  if (!CheckPeriodicSites(sites, L, error))
  {
    return false;
  }
  bool simplicial = false;
  if (!RingsFromPeriodicTriangulation(sites, L, simplicial, visit, error))
  {
    return false;
  }
  return simplicial || RingsFromReplicatedTriangulation(sites, L, visit, error);
}
} // namespace

bool PeriodicVoronoi(const std::vector<Vec2>& sites, double L, Mesh& out, std::string* error)
{
  if (sites.size() < 3)
  {
    return Fail(error, "a periodic network needs at least 3 cells");
  }
  std::vector<Vec2> junctions;
  std::unordered_map<FaceId, Index, FaceIdHash> junctionOf; // faces without a token
  std::vector<Index> junctionOfToken(2 * sites.size(), None);
  std::vector<std::vector<CycleEntry>> cycles(sites.size());
  std::vector<SortedFace> sorted;
  auto visit = [&](Index i, const std::vector<RingFace>& ring) {
    sorted.clear();
    std::size_t start = 0;
    for (const RingFace& f : ring)
    {
      sorted.push_back(Sort(f));
      if (sorted.back().id < sorted[start].id)
      {
        start = sorted.size() - 1;
      }
    }
    auto& cyc = cycles[i];
    cyc.clear();
    for (std::size_t k = 0; k < ring.size(); ++k)
    {
      const std::size_t r = (start + k) % ring.size();
      const RingFace& f = ring[r];
      const Corner c = RingCorner(f, sorted[r], sites, L);
      Index j = None;
      if (f.token >= 0 && static_cast<std::size_t>(f.token) < junctionOfToken.size())
      {
        Index& slot = junctionOfToken[f.token];
        if (slot == None)
        {
          slot = static_cast<Index>(junctions.size());
          junctions.push_back(c.canonical);
        }
        j = slot;
      }
      else
      {
        auto ins = junctionOf.emplace(sorted[r].id, static_cast<Index>(junctions.size()));
        if (ins.second)
        {
          junctions.push_back(c.canonical);
        }
        j = ins.first->second;
      }
      const int across = Cw(f.self);
      cyc.push_back({ j, c.inFrame,
        FilmKey(i, f.site[across], f.ox[across], f.oy[across]), 0.0 });
    }
  };
  if (!PeriodicRings(sites, L, visit, error))
  {
    return false;
  }
  return BuildFromCycles(Boundary::Periodic, L, L, junctions, cycles, 1.0, out, error);
}

bool PeriodicLloydStep(std::vector<Vec2>& sites, double L, std::string* error)
{
  std::vector<Vec2> next(sites.size());
  auto visit = [&](Index i, const std::vector<RingFace>& ring) {
    double a = 0.0, cx = 0.0, cy = 0.0;
    const std::size_t n = ring.size();
    Vec2 prev = RingCorner(ring[n - 1], Sort(ring[n - 1]), sites, L).inFrame - sites[i];
    for (std::size_t k = 0; k < n; ++k)
    {
      const Vec2 p = prev;
      const Vec2 q = RingCorner(ring[k], Sort(ring[k]), sites, L).inFrame - sites[i];
      const double c = Cross(p, q);
      a += c;
      cx += (p.x + q.x) * c;
      cy += (p.y + q.y) * c;
      prev = q;
    }
    const Vec2 s = sites[i] + Vec2{ cx / (3.0 * a), cy / (3.0 * a) };
    next[i] = { Wrap(s.x, L), Wrap(s.y, L) };
  };
  if (!PeriodicRings(sites, L, visit, error))
  {
    return false;
  }
  sites = std::move(next);
  return true;
}

} // namespace foam
