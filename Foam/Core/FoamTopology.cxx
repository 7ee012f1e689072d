#include "FoamTopology.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace foam
{

const char* T1RefusalName(T1Refusal r)
{
  switch (r)
  {
    case T1Refusal::Done:
      return "made";
    case T1Refusal::CellWouldHaveOneSide:
      return "a cell on the film has only two sides";
    case T1Refusal::SameCellAtBothEnds:
      return "the same cell is at both ends of the film";
    case T1Refusal::BadLength:
      return "the new length is not positive";
  }
  return "?";
}

T1Refusal CheckT1(const Mesh& m, Index film)
{
  const Index h = 2 * film, t = h + 1;
  const Index ha2 = m.NextAround(m.NextAround(h));
  const Index tb2 = m.NextAround(m.NextAround(t));
  if (m.Sides(m.Face(h)) <= 2 || m.Sides(m.Face(t)) <= 2)
  {
    return T1Refusal::CellWouldHaveOneSide;
  }
  if (m.Face(ha2) == m.Face(tb2))
  {
    return T1Refusal::SameCellAtBothEnds;
  }
  return T1Refusal::Done;
}

T1Refusal T1Flip(Mesh& m, Index film, double newLength, T1Undo* undo)
{
  if (!(newLength > 0.0) || !std::isfinite(newLength))
  {
    return T1Refusal::BadLength;
  }
  const T1Refusal why = CheckT1(m, film);
  if (why != T1Refusal::Done)
  {
    return why;
  }
  const Index h = 2 * film, t = h + 1;
  const Index a = m.Origin(h), b = m.Origin(t);
  // Around a: h (P on its left), ha1 (Q), ha2 (R). Around b: t (Q), tb1 (P), tb2 (S).
  const Index ha1 = m.NextAround(h), ha2 = m.NextAround(ha1);
  const Index tb1 = m.NextAround(t), tb2 = m.NextAround(tb1);
  const Index P = m.Face(h), Q = m.Face(t), R = m.Face(ha2), S = m.Face(tb2);
  if (undo)
  {
    undo->film = film;
    const Index touched[10] = { h, t, ha1, Mesh::Twin(ha1), ha2, Mesh::Twin(ha2), tb1,
      Mesh::Twin(tb1), tb2, Mesh::Twin(tb2) };
    for (int k = 0; k < 10; ++k)
    {
      undo->halfEdge[k] = touched[k];
      undo->savedHalfEdge[k] = m.halfEdges[touched[k]];
    }
    undo->junction[0] = a;
    undo->junction[1] = b;
    undo->savedJunction[0] = m.junctions[a];
    undo->savedJunction[1] = m.junctions[b];
    undo->cell[0] = P;
    undo->cell[1] = Q;
    undo->savedCellHalfEdge[0] = m.cells[P].halfEdge;
    undo->savedCellHalfEdge[1] = m.cells[Q].halfEdge;
    const Index films[5] = { film, Mesh::FilmOf(ha1), Mesh::FilmOf(ha2), Mesh::FilmOf(tb1),
      Mesh::FilmOf(tb2) };
    for (int k = 0; k < 5; ++k)
    {
      undo->film5[k] = films[k];
      undo->bulge[k] = m.bulges[films[k]];
    }
  }

  // Unwrapped positions in a's frame.
  const Vec2 pa = m.junctions[a].pos;
  const Vec2 chord = m.Chord(h);
  const Vec2 pb = pa + chord;
  const Vec2 farA1 = pa + m.Chord(ha1), farA2 = pa + m.Chord(ha2);
  const Vec2 farB1 = pb + m.Chord(tb1), farB2 = pb + m.Chord(tb2);
  const Vec2 mid = 0.5 * (pa + pb);
  const double L = Norm(chord);
  Vec2 normal{ -chord.y, chord.x }; // towards P
  if (L > 0.0)
  {
    normal = (1.0 / L) * normal;
  }
  else
  {
    normal = { 0.0, 1.0 };
  }
  const Vec2 na = mid + (0.5 * newLength) * normal;
  const Vec2 nb = mid - (0.5 * newLength) * normal;

  // Relink (see the file comment): P loses h, Q loses t, R gains t, S gains h.
  auto link = [&](Index x, Index y) {
    m.halfEdges[x].next = y;
    m.halfEdges[y].prev = x;
  };
  link(Mesh::Twin(ha2), tb1);
  link(Mesh::Twin(tb2), ha1);
  link(Mesh::Twin(ha1), t);
  link(t, ha2);
  link(Mesh::Twin(tb1), h);
  link(h, tb2);
  m.halfEdges[tb1].origin = a;
  m.halfEdges[ha1].origin = b;
  m.halfEdges[h].face = S;
  m.halfEdges[t].face = R;
  if (m.cells[P].halfEdge == h)
  {
    m.cells[P].halfEdge = tb1;
  }
  if (m.cells[Q].halfEdge == t)
  {
    m.cells[Q].halfEdge = ha1;
  }
  m.junctions[a].halfEdge = h;
  m.junctions[b].halfEdge = t;
  m.bulges[film] = 0.0;
  m.junctions[a].pos = na;
  m.junctions[b].pos = nb;

  if (m.IsPeriodic())
  {
    // Offsets from the unwrapped positions: the end's image relative to the start's.
    auto setOffset = [&](Index he, Vec2 from, Vec2 to) {
      const Vec2 pf = m.junctions[m.Origin(he)].pos, pt = m.junctions[m.Dest(he)].pos;
      const Vec2 d = (to - from) - (pt - pf);
      const int ox = static_cast<int>(std::lround(d.x / m.lx));
      const int oy = static_cast<int>(std::lround(d.y / m.ly));
      m.halfEdges[he].ox = ox;
      m.halfEdges[he].oy = oy;
      m.halfEdges[Mesh::Twin(he)].ox = -ox;
      m.halfEdges[Mesh::Twin(he)].oy = -oy;
    };
    m.junctions[a].pos = na;
    m.junctions[b].pos = nb;
    setOffset(h, na, nb);
    setOffset(ha2, na, farA2);
    setOffset(tb1, na, farB1);
    setOffset(ha1, nb, farA1);
    setOffset(tb2, nb, farB2);
    m.WrapJunction(a);
    m.WrapJunction(b);
  }
  return T1Refusal::Done;
}

void UndoT1(Mesh& m, const T1Undo& u)
{
  for (int k = 0; k < 10; ++k)
  {
    m.halfEdges[u.halfEdge[k]] = u.savedHalfEdge[k];
  }
  for (int k = 0; k < 2; ++k)
  {
    m.junctions[u.junction[k]] = u.savedJunction[k];
    m.cells[u.cell[k]].halfEdge = u.savedCellHalfEdge[k];
  }
  for (int k = 0; k < 5; ++k)
  {
    m.bulges[u.film5[k]] = u.bulge[k];
  }
}

} // namespace foam

namespace foam
{

const char* RemovalRefusalName(RemovalRefusal r)
{
  switch (r)
  {
    case RemovalRefusal::Done:
      return "removed";
    case RemovalRefusal::NotACell:
      return "not a real cell";
    case RemovalRefusal::WrongSides:
      return "the cell has neither two nor three sides";
    case RemovalRefusal::NeighbourTooSmall:
      return "a neighbour would be left with fewer than two sides";
    case RemovalRefusal::LastCells:
      return "too few cells are left to remove one";
    case RemovalRefusal::NoFlipPossible:
      return "no film of the cell may flip";
  }
  return "?";
}

std::vector<std::pair<double, std::int64_t>> SmallCells(const Mesh& m, double t2Area, double anySides)
{
  std::vector<std::pair<double, std::int64_t>> small;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      const double a = m.cells[f].targetArea;
      if (a <= anySides || (a <= t2Area && m.Sides(f) <= 3)) // (sides walk the cell: last)
      {
        small.emplace_back(a, m.cells[f].id);
      }
    }
  }
  std::sort(small.begin(), small.end());
  return small;
}

Index FindCell(const Mesh& m, std::int64_t id)
{
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f) && m.cells[f].id == id)
    {
      return f;
    }
  }
  return None;
}

std::array<std::int64_t, 4> FilmCells(const Mesh& m, Index e)
{
  auto id = [&](Index f) { return m.IsGhost(f) ? std::int64_t{ -1 } : m.cells[f].id; };
  const Index h = 2 * e, t = Mesh::Twin(h);
  const std::int64_t a = id(m.Face(h)), b = id(m.Face(t));
  const std::int64_t c = id(m.Face(Mesh::Twin(m.Next(h)))), d = id(m.Face(Mesh::Twin(m.Next(t))));
  return { std::min(a, b), std::max(a, b), std::min(c, d), std::max(c, d) };
}

namespace
{
/** Moves the last film into film e's place (e's half-edges must be unreferenced). */
void RemoveFilm(Mesh& m, Index e)
{
  const Index last = m.NumberOfFilms() - 1;
  if (e != last)
  {
    for (int k = 0; k < 2; ++k)
    {
      const Index o = 2 * last + k, h = 2 * e + k;
      m.halfEdges[h] = m.halfEdges[o];
    }
    m.bulges[e] = m.bulges[last];
    for (int k = 0; k < 2; ++k)
    {
      const Index o = 2 * last + k, h = 2 * e + k;
      HalfEdge& x = m.halfEdges[h];
      // A neighbour link may point at the moved twin (next == twin only at a dead end, never in
      // a trivalent network); fix both directions by the old index.
      m.halfEdges[x.prev == (o ^ 1) ? (h ^ 1) : x.prev].next = h;
      m.halfEdges[x.next == (o ^ 1) ? (h ^ 1) : x.next].prev = h;
      if (m.junctions[x.origin].halfEdge == o)
      {
        m.junctions[x.origin].halfEdge = h;
      }
      if (m.cells[x.face].halfEdge == o)
      {
        m.cells[x.face].halfEdge = h;
      }
    }
  }
  m.halfEdges.pop_back();
  m.halfEdges.pop_back();
  m.bulges.pop_back();
}

/** Moves the last junction into v's place (nothing may start at v); returns the old index of the
 *  junction now at v (or None). */
Index RemoveJunction(Mesh& m, Index v)
{
  const Index last = m.NumberOfJunctions() - 1;
  Index moved = None;
  if (v != last)
  {
    m.junctions[v] = m.junctions[last];
    Index h = m.junctions[v].halfEdge;
    for (int k = 0; k < 3; ++k)
    {
      m.halfEdges[h].origin = v;
      h = m.NextAround(h);
    }
    moved = last;
  }
  m.junctions.pop_back();
  return moved;
}

void MoveFace(Mesh& m, Index from, Index to)
{
  m.cells[to] = m.cells[from];
  const Index start = m.cells[to].halfEdge;
  Index h = start;
  do
  {
    m.halfEdges[h].face = to;
    h = m.Next(h);
  } while (h != start);
}

/** Removes real cell f (no half-edge may have it as face); the ghost stays last. */
void RemoveFace(Mesh& m, Index f)
{
  const Index last = m.NumberOfFaces() - 1;
  if (m.ghost != None)
  {
    const Index lastReal = last - 1;
    if (f != lastReal)
    {
      MoveFace(m, lastReal, f);
    }
    MoveFace(m, last, lastReal);
    m.ghost = lastReal;
  }
  else if (f != last)
  {
    MoveFace(m, last, f);
  }
  m.cells.pop_back();
}

void SetOffset(Mesh& m, Index h, int ox, int oy)
{
  m.halfEdges[h].ox = ox;
  m.halfEdges[h].oy = oy;
  m.halfEdges[Mesh::Twin(h)].ox = -ox;
  m.halfEdges[Mesh::Twin(h)].oy = -oy;
}

void ShareTarget(Mesh& m, Index f, const std::vector<Index>& around)
{
  int real = 0;
  for (Index n : around)
  {
    real += !m.IsGhost(n);
  }
  for (Index n : around)
  {
    if (!m.IsGhost(n))
    {
      m.cells[n].targetArea += m.cells[f].targetArea / real;
    }
  }
}

/** Removes films, junctions (keeping track of `keep`) and the face; indices in descending order. */
void RemoveElements(Mesh& m, std::vector<Index> films, std::vector<Index> junctions, Index face,
  Index& keep)
{
  std::sort(films.rbegin(), films.rend());
  for (Index e : films)
  {
    RemoveFilm(m, e);
  }
  std::sort(junctions.rbegin(), junctions.rend());
  for (Index v : junctions)
  {
    if (RemoveJunction(m, v) == keep)
    {
      keep = v;
    }
  }
  RemoveFace(m, face);
}
} // namespace

RemovalRefusal CheckRemoval(const Mesh& m, Index f)
{
  if (f < 0 || f >= m.NumberOfFaces() || m.IsGhost(f))
  {
    return RemovalRefusal::NotACell;
  }
  const int n = m.Sides(f);
  if (n != 2 && n != 3)
  {
    return RemovalRefusal::WrongSides;
  }
  if (m.NumberOfCells() <= (m.IsPeriodic() ? 3 : 2))
  {
    return RemovalRefusal::LastCells;
  }
  for (Index h : m.FaceHalfEdges(f))
  {
    if (m.Sides(m.Face(Mesh::Twin(h))) < (n == 3 ? 3 : 4))
    {
      return RemovalRefusal::NeighbourTooSmall;
    }
  }
  return RemovalRefusal::Done;
}

RemovalRefusal RemoveCell(Mesh& m, Index f, std::vector<std::int64_t>* neighbours)
{
  const RemovalRefusal why = CheckRemoval(m, f);
  if (why != RemovalRefusal::Done)
  {
    return why;
  }
  const std::vector<Index> hs = m.FaceHalfEdges(f);
  std::vector<Index> around;
  for (Index h : hs)
  {
    around.push_back(m.Face(Mesh::Twin(h)));
  }
  if (neighbours)
  {
    neighbours->clear();
    for (Index n : around)
    {
      neighbours->push_back(m.cells[n].id);
    }
  }
  ShareTarget(m, f, around);
  auto link = [&](Index x, Index y) {
    m.halfEdges[x].next = y;
    m.halfEdges[y].prev = x;
  };
  auto fixFace = [&](Index face, std::initializer_list<Index> old, Index now) {
    for (Index o : old)
    {
      if (m.cells[face].halfEdge == o)
      {
        m.cells[face].halfEdge = now;
      }
    }
  };
  Index keep = None;
  if (hs.size() == 3)
  {
    // h0: a->b, h1: b->c, h2: c->a; the third films g_x leave x between the neighbours.
    const Index h0 = hs[0], h1 = hs[1], h2 = hs[2];
    const Index t0 = Mesh::Twin(h0), t1 = Mesh::Twin(h1), t2 = Mesh::Twin(h2);
    const Index a = m.Origin(h0), b = m.Origin(h1), c = m.Origin(h2);
    const Index ga = m.Next(t0), gb = m.Next(t1), gc = m.Next(t2);
    // The new junction in a's frame: the mean of the three (unwrapped) corners.
    const Vec2 pa = m.junctions[a].pos;
    const Vec2 pb = pa + m.Chord(h0);
    const Vec2 pc = pa + m.Chord(t2);
    const HalfEdge eb = m.halfEdges[h0], ec = m.halfEdges[t2];
    const HalfEdge fb = m.halfEdges[gb], fc = m.halfEdges[gc];
    link(Mesh::Twin(gb), ga);
    link(Mesh::Twin(gc), gb);
    link(Mesh::Twin(ga), gc);
    m.halfEdges[gb].origin = a;
    m.halfEdges[gc].origin = a;
    if (m.IsPeriodic())
    {
      SetOffset(m, gb, eb.ox + fb.ox, eb.oy + fb.oy);
      SetOffset(m, gc, ec.ox + fc.ox, ec.oy + fc.oy);
    }
    m.junctions[a].halfEdge = ga;
    m.junctions[a].pos = (1.0 / 3.0) * (pa + pb + pc);
    fixFace(around[0], { t0 }, ga);
    fixFace(around[1], { t1 }, gb);
    fixFace(around[2], { t2 }, gc);
    keep = a;
    RemoveElements(m, { Mesh::FilmOf(h0), Mesh::FilmOf(h1), Mesh::FilmOf(h2) }, { b, c }, f, keep);
  }
  else
  {
    // h0: a->b, h1: b->a; ga leaves a (N0 on its left), gb leaves b (N1 on its left). The films
    // ga and gb become one film from y = dest(gb) to x = dest(ga), stored in ga's film.
    const Index h0 = hs[0], h1 = hs[1];
    const Index t0 = Mesh::Twin(h0), t1 = Mesh::Twin(h1);
    const Index a = m.Origin(h0), b = m.Origin(h1);
    const Index ga = m.Next(t0), gb = m.Next(t1);
    const Index y = m.Dest(gb);
    const Index before0 = m.Prev(Mesh::Twin(gb)), after1 = m.Next(gb);
    int ox = 0, oy = 0;
    for (Index h : { Mesh::Twin(gb), t0, ga })
    {
      ox += m.halfEdges[h].ox;
      oy += m.halfEdges[h].oy;
    }
    link(before0, ga);
    link(Mesh::Twin(ga), after1);
    m.halfEdges[ga].origin = y;
    if (m.junctions[y].halfEdge == Mesh::Twin(gb))
    {
      m.junctions[y].halfEdge = ga;
    }
    SetOffset(m, ga, ox, oy);
    m.SetBulge(ga, 0.0);
    fixFace(around[0], { Mesh::Twin(gb), t0 }, ga);
    fixFace(around[1], { t1, gb }, Mesh::Twin(ga));
    keep = y;
    RemoveElements(m, { Mesh::FilmOf(h0), Mesh::FilmOf(h1), Mesh::FilmOf(gb) }, { a, b }, f, keep);
  }
  m.WrapJunction(keep);
  return RemovalRefusal::Done;
}

CollapseResult CollapseCell(Mesh& m, std::int64_t id, double newLength)
{
  CollapseResult r;
  Index f = FindCell(m, id);
  if (f == None)
  {
    r.result = RemovalRefusal::NotACell;
    return r;
  }
  while (m.Sides(f) > 3)
  {
    // The shortest film that may flip.
    Index best = None;
    double shortest = 0.0;
    for (Index h : m.FaceHalfEdges(f))
    {
      const Index e = Mesh::FilmOf(h);
      const Vec2 c = m.Chord(h);
      const double L = Norm(c);
      if (CheckT1(m, e) == T1Refusal::Done && (best == None || L < shortest))
      {
        best = e;
        shortest = L;
      }
    }
    if (best == None || T1Flip(m, best, newLength) != T1Refusal::Done)
    {
      r.result = RemovalRefusal::NoFlipPossible;
      return r;
    }
    ++r.t1Flips;
  }
  r.result = RemoveCell(m, f);
  return r;
}

std::uint64_t HilbertIndex(std::uint32_t x, std::uint32_t y)
{
  constexpr std::uint32_t n = 1u << 16;
  std::uint64_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2)
  {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += static_cast<std::uint64_t>(s) * s * ((3 * rx) ^ ry);
    if (ry == 0)
    {
      if (rx == 1)
      {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

std::vector<Index> RenumberAlongHilbertCurve(Mesh& m)
{
  const Index nf = m.NumberOfFaces(), nv = m.NumberOfJunctions(), ne = m.NumberOfFilms();
  // The square the keys span: the period, or the junctions' bounding box.
  double x0 = 0.0, y0 = 0.0, x1 = m.lx, y1 = m.ly;
  if (!m.IsPeriodic())
  {
    x0 = y0 = std::numeric_limits<double>::infinity();
    x1 = y1 = -x0;
    for (const Junction& j : m.junctions)
    {
      x0 = std::min(x0, j.pos.x);
      y0 = std::min(y0, j.pos.y);
      x1 = std::max(x1, j.pos.x);
      y1 = std::max(y1, j.pos.y);
    }
  }
  const double size = std::max(x1 - x0, y1 - y0);
  const double scale = size > 0.0 ? 65536.0 / size : 0.0;
  auto square = [scale](double v) {
    const double q = v * scale;
    return static_cast<std::uint32_t>(q >= 0.0 ? std::min(q, 65535.0) : 0.0); // NaN: 0
  };
  std::vector<std::pair<std::uint64_t, Index>> key;
  key.reserve(nf);
  for (Index f = 0; f < nf; ++f)
  {
    if (!m.IsGhost(f))
    {
      const Vec2 p = m.junctions[m.halfEdges[m.cells[f].halfEdge].origin].pos;
      key.emplace_back(HilbertIndex(square(p.x - x0), square(p.y - y0)), f);
    }
  }
  std::sort(key.begin(), key.end());
  std::vector<Index> face(nf, None), junction(nv, None), film(ne, None);
  Index cells = 0, junctions = 0, films = 0;
  for (const auto& [k, f] : key)
  {
    face[f] = cells++;
    const Index start = m.cells[f].halfEdge;
    Index h = start;
    do
    {
      const Index v = m.halfEdges[h].origin;
      junction[v] = junction[v] == None ? junctions++ : junction[v];
      film[h / 2] = film[h / 2] == None ? films++ : film[h / 2];
      h = m.halfEdges[h].next;
    } while (h != start);
  }
  if (m.ghost != None)
  {
    face[m.ghost] = cells++;
    m.ghost = face[m.ghost];
  }
  // Junctions and films only the ghost meets (none in a valid network): after the others.
  for (Index& v : junction)
  {
    v = v == None ? junctions++ : v;
  }
  for (Index& e : film)
  {
    e = e == None ? films++ : e;
  }
  auto halfEdge = [&film](Index h) { return h == None ? None : 2 * film[h / 2] + (h & 1); };
  std::vector<Junction> js(nv);
  for (Index v = 0; v < nv; ++v)
  {
    js[junction[v]] = { m.junctions[v].pos, halfEdge(m.junctions[v].halfEdge) };
  }
  std::vector<HalfEdge> hs(m.halfEdges.size());
  std::vector<double> bulges(ne);
  for (Index h = 0; h < m.NumberOfHalfEdges(); ++h)
  {
    const HalfEdge& o = m.halfEdges[h];
    hs[halfEdge(h)] = { o.origin == None ? None : junction[o.origin],
      o.face == None ? None : face[o.face], halfEdge(o.next), halfEdge(o.prev), o.ox, o.oy };
  }
  for (Index e = 0; e < ne; ++e)
  {
    bulges[film[e]] = m.bulges[e];
  }
  std::vector<Cell> cs(nf);
  for (Index f = 0; f < nf; ++f)
  {
    cs[face[f]] = m.cells[f];
    cs[face[f]].halfEdge = halfEdge(m.cells[f].halfEdge);
  }
  m.junctions = std::move(js);
  m.halfEdges = std::move(hs);
  m.bulges = std::move(bulges);
  m.cells = std::move(cs);
  return face;
}

} // namespace foam
