#include "FoamGenerators.h"

#include "FoamGeometry.h"
#include "FoamRandom.h"
#include "FoamText.h"
#include "FoamTopology.h"
#include "FoamVoronoi.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>

namespace foam
{

namespace
{
constexpr int MaxAttempts = 1000;
}

const char* NetworkKindName(NetworkKind k)
{
  switch (k)
  {
    case NetworkKind::Voronoi:
      return "voronoi";
    case NetworkKind::Honeycomb:
      return "honeycomb";
    case NetworkKind::Double:
      return "double";
    case NetworkKind::Triple:
      return "triple";
    case NetworkKind::Flower:
      return "flower";
  }
  return "?";
}

bool ParseNetworkKind(const std::string& s, NetworkKind& k)
{
  for (NetworkKind c : { NetworkKind::Voronoi, NetworkKind::Honeycomb, NetworkKind::Double,
         NetworkKind::Triple, NetworkKind::Flower })
  {
    if (s == NetworkKindName(c))
    {
      k = c;
      return true;
    }
  }
  return false;
}

bool CheckGeneratorOptions(const GeneratorOptions& o, std::string* error)
{
  const bool exact = o.kind == NetworkKind::Double || o.kind == NetworkKind::Triple ||
    o.kind == NetworkKind::Flower;
  if (exact && o.boundary != Boundary::Free)
  {
    return Fail(error, Cat("the ", NetworkKindName(o.kind), " cluster has a free boundary only"));
  }
  if (!exact)
  {
    const long long minCells = o.boundary == Boundary::Free ? 2 : (o.kind == NetworkKind::Voronoi ? 3 : 4);
    if (o.cells < minCells || o.cells > MaxCells)
    {
      return Fail(error, Cat("--cells must be between ", minCells, " and ", MaxCells, " for a ",
        BoundaryName(o.boundary), " ", NetworkKindName(o.kind), " network (got ", o.cells, ")"));
    }
  }
  if (o.lloyd < 0 || o.lloyd > 100000)
  {
    return Fail(error, Cat("--lloyd must be between 0 and 100000 (got ", o.lloyd, ")"));
  }
  if (!std::isfinite(o.polydispersity) || o.polydispersity < 0.0 || o.polydispersity > 10.0)
  {
    return Fail(error, Cat("--polydispersity must be between 0 and 10 (got ", o.polydispersity,
      ")"));
  }
  if (!std::isfinite(o.areaRatio) || !(o.areaRatio > 0.0) || o.areaRatio > 1e6 ||
    o.areaRatio < 1e-6)
  {
    return Fail(error, Cat("--ratio must be between 1e-6 and 1e6 (got ", o.areaRatio, ")"));
  }
  if (o.kind == NetworkKind::Flower && (o.sides < 3 || o.sides > 1000))
  {
    return Fail(error, Cat("--sides must be between 3 and 1000 (got ", o.sides, ")"));
  }
  if (!std::isfinite(o.ghostPressure))
  {
    return Fail(error, "--ghost-pressure must be finite");
  }
  if (!std::isfinite(o.gamma) || !(o.gamma > 0.0))
  {
    return Fail(error, Cat("--gamma must be positive and finite (got ", o.gamma, ")"));
  }
  return true;
}

Index StraightenFilms(Mesh& mesh)
{
  std::vector<char> lens(mesh.NumberOfFilms(), 0);
  for (Index f = 0; f < mesh.NumberOfFaces(); ++f)
  {
    if (!mesh.IsGhost(f) && mesh.Sides(f) == 2)
    {
      for (Index h : mesh.FaceHalfEdges(f))
      {
        lens[Mesh::FilmOf(h)] = 1;
      }
    }
  }
  Index kept = 0;
  for (Index e = 0; e < mesh.NumberOfFilms(); ++e)
  {
    kept += lens[e];
    mesh.bulges[e] = lens[e] ? mesh.bulges[e] : 0.0;
  }
  const double reference = mesh.ghost != None ? mesh.cells[mesh.ghost].pressure : 1.0;
  for (Cell& c : mesh.cells)
  {
    c.pressure = reference;
  }
  return kept;
}

void ScaleToUnitMeanArea(Mesh& mesh)
{
  const double total = TotalCellArea(mesh);
  const double n = mesh.NumberOfCells();
  if (total > 0.0 && n > 0)
  {
    mesh.Scale(std::sqrt(n / total));
  }
}

void ApplyPolydispersity(Mesh& mesh, double cv, std::uint64_t seed)
{
  if (!(cv > 0.0))
  {
    return;
  }
  Random rng(seed ^ 0x9e3779b97f4a7c15ull);
  const double s2 = std::log1p(cv * cv);
  const double s = std::sqrt(s2);
  double before = 0.0, after = 0.0;
  for (Index f = 0; f < mesh.NumberOfFaces(); ++f)
  {
    if (mesh.IsGhost(f))
    {
      continue;
    }
    Cell& c = mesh.cells[f];
    before += c.targetArea;
    c.targetArea *= std::exp(s * rng.Normal() - 0.5 * s2);
    after += c.targetArea;
  }
  const double k = mesh.IsPeriodic() ? mesh.lx * mesh.ly / after : before / after;
  for (Index f = 0; f < mesh.NumberOfFaces(); ++f)
  {
    if (!mesh.IsGhost(f))
    {
      mesh.cells[f].targetArea *= k;
    }
  }
  BalancePeriodicTargets(mesh);
}

// ---------------------------------------------------------------------------------------------
// The exact clusters.

bool MakeDoubleBubble(double ratio, double pg, double gamma, Mesh& out, std::string* error)
{
  // Chord from J0 = (0,-h) to J1 = (0,h). Bulges of the three films, for the direction J0 -> J1:
  // right outer 2pi/3 + phi, middle phi, left outer phi - 2pi/3 (all at 120 degrees, and the
  // middle curvature is the difference of the outer ones for any phi). phi sets the area ratio.
  const double third = 2.0 * Pi / 3.0;
  auto areas = [&](double phi, double h, double& left, double& right) {
    const double L = 2.0 * h;
    right = SegmentArea(third + phi, L) - SegmentArea(phi, L);
    left = SegmentArea(phi, L) - SegmentArea(phi - third, L);
  };
  double lo = -Pi / 3.0, hi = Pi / 3.0, phi = 0.0;
  if (ratio != 1.0)
  {
    for (int it = 0; it < 200; ++it)
    {
      phi = 0.5 * (lo + hi);
      double l, r;
      areas(phi, 1.0, l, r);
      if (r / l < ratio)
      {
        lo = phi;
      }
      else
      {
        hi = phi;
      }
    }
    phi = 0.5 * (lo + hi);
  }
  double l1, r1;
  areas(phi, 1.0, l1, r1);
  const double h = std::sqrt(2.0 / (l1 + r1)); // total area 2: mean cell area 1
  MeshBuilder b(Boundary::Free);
  const Index j0 = b.AddJunction({ 0.0, -h });
  const Index j1 = b.AddJunction({ 0.0, h });
  const Index eR = b.AddFilm(j0, j1, 0, 0, third + phi);
  const Index eM = b.AddFilm(j0, j1, 0, 0, phi);
  const Index eL = b.AddFilm(j0, j1, 0, 0, phi - third);
  double aL, aR;
  areas(phi, h, aL, aR);
  const double kR = std::sin(third + phi) / h;
  const double kL = std::sin(third - phi) / h;
  b.AddCell({ 2 * eL + 1, 2 * eM }, aL, pg + 2.0 * gamma * kL, 0);
  b.AddCell({ 2 * eR, 2 * eM + 1 }, aR, pg + 2.0 * gamma * kR, 1);
  b.SetGhostPressure(pg);
  return b.Build(out, error);
}

bool MakeTripleBubble(double pg, double gamma, Mesh& out, std::string* error)
{
  // Cell area d^2 (sqrt(3)/4 + 3 pi/8) = 1.
  const double d = 1.0 / std::sqrt(std::sqrt(3.0) / 4.0 + 3.0 * Pi / 8.0);
  MeshBuilder b(Boundary::Free);
  const Index o = b.AddJunction({ 0.0, 0.0 });
  Index p[3], e[3], a[3];
  for (int k = 0; k < 3; ++k)
  {
    const double ang = Pi / 2.0 + k * 2.0 * Pi / 3.0;
    p[k] = b.AddJunction({ d * std::cos(ang), d * std::sin(ang) });
  }
  for (int k = 0; k < 3; ++k)
  {
    e[k] = b.AddFilm(o, p[k]);
  }
  for (int k = 0; k < 3; ++k)
  {
    a[k] = b.AddFilm(p[k], p[(k + 1) % 3], 0, 0, Pi / 2.0);
  }
  const double r = d * std::sqrt(3.0) / 2.0;
  for (int k = 0; k < 3; ++k)
  {
    b.AddCell({ 2 * e[k], 2 * a[k], 2 * e[(k + 1) % 3] + 1 }, 1.0, pg + 2.0 * gamma / r, k);
  }
  b.SetGhostPressure(pg);
  if (!b.Build(out, error))
  {
    return false;
  }
  SetTargetAreasToAreas(out);
  return true;
}

bool MakeFlower(int n, double pg, Mesh& out, std::string* error)
{
  if (n < 3)
  {
    return Fail(error, "a flower needs a central cell of at least 3 sides");
  }
  const double s = std::sin(2.0 * Pi / n);
  const double a = std::sqrt(2.0 / (n * s));        // central area 1
  const double bb = std::sqrt(a * a + 2.0 / s);     // each petal area 1
  MeshBuilder b(Boundary::Free);
  std::vector<Index> in(n), outer(n), c(n), r(n), o(n);
  for (int k = 0; k < n; ++k)
  {
    const double ang = 2.0 * Pi * k / n;
    in[k] = b.AddJunction({ a * std::cos(ang), a * std::sin(ang) });
  }
  for (int k = 0; k < n; ++k)
  {
    const double ang = 2.0 * Pi * k / n;
    outer[k] = b.AddJunction({ bb * std::cos(ang), bb * std::sin(ang) });
  }
  for (int k = 0; k < n; ++k)
  {
    c[k] = b.AddFilm(in[k], in[(k + 1) % n]);
  }
  for (int k = 0; k < n; ++k)
  {
    r[k] = b.AddFilm(in[k], outer[k]);
  }
  for (int k = 0; k < n; ++k)
  {
    o[k] = b.AddFilm(outer[k], outer[(k + 1) % n]);
  }
  std::vector<Index> centre;
  for (int k = 0; k < n; ++k)
  {
    centre.push_back(2 * c[k]);
  }
  b.AddCell(centre, 1.0, pg, 0);
  for (int k = 0; k < n; ++k)
  {
    const int k1 = (k + 1) % n;
    b.AddCell({ 2 * c[k] + 1, 2 * r[k], 2 * o[k], 2 * r[k1] + 1 }, 1.0, pg, k + 1);
  }
  b.SetGhostPressure(pg);
  if (!b.Build(out, error))
  {
    return false;
  }
  SetTargetAreasToAreas(out);
  return true;
}

bool TilePeriodic(const Mesh& in, int nx, int ny, Mesh& out, std::string* error)
{
  if (!in.IsPeriodic())
  {
    return Fail(error, "only a periodic network can be tiled");
  }
  if (nx < 1 || ny < 1 || static_cast<long long>(nx) * ny * in.NumberOfHalfEdges() > 2000000000LL)
  {
    return Fail(error, "tile counts must be at least 1 and the result below 2e9 half-edges");
  }
  const Index copies = static_cast<Index>(nx) * ny;
  const Index nv = in.NumberOfJunctions(), ne = in.NumberOfFilms(), nf = in.NumberOfFaces();
  auto floorDiv = [](int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  // Copy of the tile reached from copy c by the lattice offset (ox, oy), and the new offset.
  auto move = [&](Index c, int ox, int oy, int* nox, int* noy) {
    const int i = static_cast<int>(c % nx) + ox, j = static_cast<int>(c / nx) + oy;
    const int ti = floorDiv(i, nx), tj = floorDiv(j, ny);
    if (nox)
    {
      *nox = ti;
      *noy = tj;
    }
    return static_cast<Index>(j - tj * ny) * nx + (i - ti * nx);
  };
  // Film e of copy c is half-edge 2e with its origin in c and its twin; half-edge h with its
  // origin in copy d is therefore new half-edge 2 (c E + e) (+1 when h is odd, with c the copy of
  // its twin's origin).
  auto newHalfEdge = [&](Index h, Index d) {
    const Index e = Mesh::FilmOf(h);
    if ((h & 1) == 0)
    {
      return 2 * (d * ne + e);
    }
    const Index c = move(d, in.halfEdges[h].ox, in.halfEdges[h].oy, nullptr, nullptr);
    return 2 * (c * ne + e) + 1;
  };
  out = Mesh();
  out.boundary = Boundary::Periodic;
  out.lx = nx * in.lx;
  out.ly = ny * in.ly;
  out.ghost = None;
  out.nextId = copies * in.nextId;
  out.junctions.resize(copies * nv);
  out.halfEdges.resize(copies * 2 * ne);
  out.bulges.resize(copies * ne);
  out.cells.resize(copies * nf);
  for (Index c = 0; c < copies; ++c)
  {
    const Vec2 shift{ (c % nx) * in.lx, (c / nx) * in.ly };
    for (Index v = 0; v < nv; ++v)
    {
      out.junctions[c * nv + v].pos = in.junctions[v].pos + shift;
      out.junctions[c * nv + v].halfEdge = newHalfEdge(in.junctions[v].halfEdge, c);
    }
    for (Index e = 0; e < ne; ++e)
    {
      out.bulges[c * ne + e] = in.bulges[e];
    }
    for (Index f = 0; f < nf; ++f)
    {
      Cell& cell = out.cells[c * nf + f];
      cell = in.cells[f];
      cell.id = c * in.nextId + in.cells[f].id;
      // Walk the cycle from its stored half-edge with its origin in copy c.
      const Index start = in.cells[f].halfEdge;
      cell.halfEdge = newHalfEdge(start, c);
      Index h = start, d = c;
      do
      {
        const HalfEdge& old = in.halfEdges[h];
        int ox = 0, oy = 0;
        const Index next = move(d, old.ox, old.oy, &ox, &oy);
        HalfEdge& he = out.halfEdges[newHalfEdge(h, d)];
        he.origin = d * nv + old.origin;
        he.face = c * nf + f;
        he.ox = ox;
        he.oy = oy;
        he.next = newHalfEdge(old.next, next);
        out.halfEdges[he.next].prev = newHalfEdge(h, d);
        h = old.next;
        d = next;
      } while (h != start);
      if (d != c)
      {
        return Fail(error, Cat("cell ", f, " does not close on the lattice (its offsets do not sum to zero)"));
      }
    }
  }
  return true;
}

bool MakePeriodicHoneycomb(int nx, int ny, Mesh& out, std::string* error)
{
  if (nx < 2 || ny < 2 || ny % 2 != 0)
  {
    return Fail(error, Cat("a periodic honeycomb needs nx >= 2 and an even ny >= 2 (got ", nx, " x ",
      ny, ")"));
  }
  const double a = std::sqrt(2.0 / (3.0 * std::sqrt(3.0))); // hexagon of area 1
  const double w = std::sqrt(3.0) * a;
  const double lx = nx * w, ly = ny * 1.5 * a;
  auto id = [&](int i, int j) {
    i = ((i % nx) + nx) % nx;
    j = ((j % ny) + ny) % ny;
    return j * nx + i;
  };
  auto centre = [&](int i, int j) {
    return Vec2{ (i + 0.5 * (j & 1) + 0.25) * w, (j + 0.5) * 1.5 * a };
  };
  // Corner vectors counter-clockwise from the upper right (30, 90, ..., 330 degrees).
  Vec2 corner[6];
  for (int k = 0; k < 6; ++k)
  {
    const double ang = Pi / 6.0 + k * Pi / 3.0;
    corner[k] = { a * std::cos(ang), a * std::sin(ang) };
  }
  const int n = nx * ny;
  auto wrap = [&](Vec2 p) {
    p.x -= std::floor(p.x / lx) * lx;
    p.y -= std::floor(p.y / ly) * ly;
    if (p.x >= lx)
    {
      p.x = 0.0;
    }
    if (p.y >= ly)
    {
      p.y = 0.0;
    }
    return p;
  };
  // Each cell owns its upper-right (2c+1) and top (2c) junctions.
  std::vector<Vec2> junctions(2 * n);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const Vec2 c = centre(i, j);
      junctions[2 * id(i, j)] = wrap(c + corner[1]);
      junctions[2 * id(i, j) + 1] = wrap(c + corner[0]);
    }
  }
  std::vector<std::vector<CycleEntry>> cycles(n);
  for (int j = 0; j < ny; ++j)
  {
    const bool odd = j & 1;
    for (int i = 0; i < nx; ++i)
    {
      const int c = id(i, j);
      // Neighbours across sides 0..5 (directions 60, 120, 180, 240, 300, 0 degrees).
      const int nb[6] = { odd ? id(i + 1, j + 1) : id(i, j + 1), odd ? id(i, j + 1) : id(i - 1, j + 1),
        id(i - 1, j), odd ? id(i, j - 1) : id(i - 1, j - 1), odd ? id(i + 1, j - 1) : id(i, j - 1),
        id(i + 1, j) };
      // Owners of the six corners.
      const Index owner[6] = { 2 * c + 1, 2 * c, 2 * id(i - 1, j) + 1, 2 * nb[3], 2 * nb[3] + 1,
        2 * nb[4] };
      const Vec2 p = centre(i, j);
      auto& cyc = cycles[c];
      for (int k = 0; k < 6; ++k)
      {
        const std::uint64_t mine = static_cast<std::uint64_t>(c) * 6 + k;
        const std::uint64_t theirs = static_cast<std::uint64_t>(nb[k]) * 6 + (k + 3) % 6;
        cyc.push_back({ owner[k], p + corner[k], std::min(mine, theirs), 0.0 });
      }
    }
  }
  return BuildFromCycles(Boundary::Periodic, lx, ly, junctions, cycles, 1.0, out, error);
}

// ---------------------------------------------------------------------------------------------
// Voronoi and honeycomb networks.

namespace
{
/** n uniform sites in the periodic square [0,S)^2, after the given Lloyd iterations. */
bool RelaxedSites(Random& rng, std::size_t n, double S, int lloyd, std::vector<Vec2>& sites,
  std::string* why)
{
  sites.resize(n);
  for (auto& s : sites)
  {
    s.x = S * rng.Uniform();
    s.y = S * rng.Uniform();
  }
  for (int k = 0; k < lloyd; ++k)
  {
    if (!PeriodicLloydStep(sites, S, why))
    {
      return false;
    }
  }
  return true;
}

/** Sites [first, last) put in the order of a Hilbert curve over the square [lo, lo + size)^2
 *  (ties in their drawn order): neighbouring cells get nearby numbers, and so do their junctions
 *  and films, numbered cell by cell. Every pass over a network (the step's test for looping
 *  cells, the assembly, the measures) then walks memory nearly in order instead of at random. */
void HilbertOrder(std::vector<Vec2>& sites, std::size_t first, std::size_t last, double lo,
  double size)
{
  const double scale = 65536.0 / size;
  auto cell = [&](double v) {
    return static_cast<std::uint32_t>(std::clamp((v - lo) * scale, 0.0, 65535.0));
  };
  struct Keyed
  {
    std::uint64_t key;
    std::size_t drawn;
    Vec2 site;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(last - first);
  for (std::size_t i = first; i < last; ++i)
  {
    keyed.push_back({ HilbertIndex(cell(sites[i].x), cell(sites[i].y)), i, sites[i] });
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.key != b.key ? a.key < b.key : a.drawn < b.drawn;
  });
  for (std::size_t k = 0; k < keyed.size(); ++k)
  {
    sites[first + k] = keyed[k].site;
  }
}

bool RandomFreeVoronoi(const GeneratorOptions& o, Mesh& out, std::string* error)
{
  // Poisson sites of unit density in a periodic square (Lloyd-relaxed there when asked, so that
  // the cluster's surroundings are as ordered as its inside); the n sites nearest the centre are
  // the cells, the sites in a ring of width W around them shape the boundary cells.
  const std::size_t n = static_cast<std::size_t>(o.cells);
  const double W = 3.0;
  const double R = std::sqrt(static_cast<double>(n) / Pi);
  const double S = 2.0 * (R + W + 2.0);
  const std::size_t total = static_cast<std::size_t>(std::ceil(S * S));
  Random rng(o.seed);
  std::string why;
  for (int attempt = 0; attempt < MaxAttempts; ++attempt)
  {
    std::vector<Vec2> sites;
    if (!RelaxedSites(rng, total, S, o.lloyd, sites, &why))
    {
      continue;
    }
    std::vector<std::pair<double, std::size_t>> byDistance(total);
    for (std::size_t i = 0; i < total; ++i)
    {
      byDistance[i] = { std::hypot(sites[i].x - S / 2, sites[i].y - S / 2), i };
    }
    std::sort(byDistance.begin(), byDistance.end());
    const double rn = byDistance[n - 1].first;
    std::vector<Vec2> chosen;
    for (const auto& [d, i] : byDistance)
    {
      if (chosen.size() >= n && d > rn + W)
      {
        break;
      }
      chosen.push_back(sites[i] - Vec2{ S / 2, S / 2 });
    }
    HilbertOrder(chosen, 0, n, -S / 2, S);
    // Boundary arcs at most 120 degrees: the area-keeping arcs of the cut can be nearly full
    // circles, which start the relaxation far from equilibrium (boundary films are gentle arcs
    // there) and let cells fold over their neighbours on the way (measured: 3 of 20 raw
    // clusters of 80 and of 300 cells did not relax; none with the cap).
    if (FreeVoronoiCluster(chosen, n, o.ghostPressure, out, &why, Pi / 3.0))
    {
      return true;
    }
  }
  return Fail(error, Cat("could not draw a valid free Voronoi cluster of ", n, " cells in ",
    MaxAttempts, " attempts (last: ", why, ")"));
}

bool RandomPeriodicVoronoi(const GeneratorOptions& o, Mesh& out, std::string* error)
{
  const std::size_t n = static_cast<std::size_t>(o.cells);
  const double L = std::sqrt(static_cast<double>(n));
  Random rng(o.seed);
  std::string why;
  for (int attempt = 0; attempt < MaxAttempts; ++attempt)
  {
    std::vector<Vec2> sites;
    // Small networks can come out invalid (a cell bordering itself): draw again.
    if (!RelaxedSites(rng, n, L, o.lloyd, sites, &why))
    {
      continue;
    }
    HilbertOrder(sites, 0, n, 0.0, L);
    if (PeriodicVoronoi(sites, L, out, &why))
    {
      return true;
    }
  }
  return Fail(error, Cat("could not draw a valid periodic Voronoi network of ", n, " cells in ",
    MaxAttempts, " attempts (last: ", why, ")"));
}

bool FreeHoneycombPatch(const GeneratorOptions& o, Mesh& out, std::string* error)
{
  // Triangular lattice of sites (hexagons of area 1): the n sites nearest the origin form the
  // cluster, the lattice sites in a ring around them shape its boundary cells.
  const std::size_t n = static_cast<std::size_t>(o.cells);
  const double d = std::sqrt(2.0 / std::sqrt(3.0));
  struct Site
  {
    long long norm; // i^2 + ij + j^2, the squared distance in lattice units
    long long i, j;
  };
  // The patch has a radius of about sqrt(n sqrt(3) / (2 pi)) lattice units; take a margin.
  const double reach = std::sqrt(static_cast<double>(n) * std::sqrt(3.0) / (2.0 * Pi)) + 6.0;
  const long long range = static_cast<long long>(std::ceil(2.0 * reach));
  const long long maxNorm = static_cast<long long>(reach * reach);
  std::vector<Site> all;
  for (long long j = -range; j <= range; ++j)
  {
    for (long long i = -range; i <= range; ++i)
    {
      const long long norm = i * i + i * j + j * j;
      if (norm <= maxNorm)
      {
        all.push_back({ norm, i, j });
      }
    }
  }
  std::sort(all.begin(), all.end(),
    [](const Site& a, const Site& b) { return std::tie(a.norm, a.j, a.i) < std::tie(b.norm, b.j, b.i); });
  if (all.size() < n)
  {
    return Fail(error, "honeycomb patch: internal range too small");
  }
  const double rn = std::sqrt(static_cast<double>(all[n - 1].norm));
  std::vector<Vec2> sites;
  for (std::size_t k = 0; k < all.size(); ++k)
  {
    const double r = std::sqrt(static_cast<double>(all[k].norm));
    if (k >= n && r > rn + 3.5)
    {
      break;
    }
    sites.push_back({ (all[k].i + 0.5 * all[k].j) * d, all[k].j * std::sqrt(3.0) / 2.0 * d });
  }
  return FreeVoronoiCluster(sites, n, o.ghostPressure, out, error);
}

bool PeriodicHoneycomb(const GeneratorOptions& o, Mesh& out, std::string* error)
{
  // nx * ny = N, ny even, nx >= 2, with the most nearly square rectangle.
  const long long n = o.cells;
  long long bestX = 0, bestY = 0;
  double bestAspect = 0.0;
  for (long long ny = 2; ny <= n / 2; ny += 2)
  {
    if (n % ny != 0)
    {
      continue;
    }
    const long long nx = n / ny;
    if (nx < 2)
    {
      continue;
    }
    const double aspect = std::abs(std::log(nx * std::sqrt(3.0) / (1.5 * ny)));
    if (bestX == 0 || aspect < bestAspect)
    {
      bestX = nx;
      bestY = ny;
      bestAspect = aspect;
    }
  }
  if (bestX == 0)
  {
    return Fail(error, Cat("a periodic honeycomb of ", n,
      " cells is impossible: it needs nx * ny cells with nx >= 2 and ny even and >= 2"));
  }
  return MakePeriodicHoneycomb(static_cast<int>(bestX), static_cast<int>(bestY), out, error);
}
} // namespace

bool GenerateNetwork(const GeneratorOptions& o, Mesh& out, std::string* error)
{
  if (!CheckGeneratorOptions(o, error))
  {
    return false;
  }
  Mesh m;
  bool ok = false;
  switch (o.kind)
  {
    case NetworkKind::Voronoi:
      ok = o.boundary == Boundary::Free ? RandomFreeVoronoi(o, m, error)
                                        : RandomPeriodicVoronoi(o, m, error);
      if (ok && o.boundary == Boundary::Free)
      {
        ScaleToUnitMeanArea(m);
      }
      break;
    case NetworkKind::Honeycomb:
      ok = o.boundary == Boundary::Free ? FreeHoneycombPatch(o, m, error)
                                        : PeriodicHoneycomb(o, m, error);
      if (ok && o.boundary == Boundary::Free)
      {
        ScaleToUnitMeanArea(m);
      }
      break;
    case NetworkKind::Double:
      ok = MakeDoubleBubble(o.areaRatio, o.ghostPressure, o.gamma, m, error);
      break;
    case NetworkKind::Triple:
      ok = MakeTripleBubble(o.ghostPressure, o.gamma, m, error);
      break;
    case NetworkKind::Flower:
      ok = MakeFlower(o.sides, o.ghostPressure, m, error);
      break;
  }
  if (!ok)
  {
    return false;
  }
  ApplyPolydispersity(m, o.polydispersity, o.seed);
  out = std::move(m);
  return true;
}

} // namespace foam
