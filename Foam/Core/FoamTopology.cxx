#include "FoamTopology.h"

#include <cmath>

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

T1Refusal T1Flip(Mesh& m, Index film, double newLength)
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

  // Unwrapped positions in a's frame.
  const Vec2 pa = m.junctions[a].pos;
  const Vec2 chord = m.Chord(h);
  const Vec2 pb = pa + chord;
  const Vec2 farA1 = pa + m.Chord(ha1), farA2 = pa + m.Chord(ha2);
  const Vec2 farB1 = pb + m.Chord(tb1), farB2 = pb + m.Chord(tb2);
  const Vec2 mid = 0.5 * (pa + pb);
  const double L = std::hypot(chord.x, chord.y);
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

} // namespace foam
