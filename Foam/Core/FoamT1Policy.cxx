#include "FoamT1Policy.h"

#include "FoamEquations.h"
#include "FoamGeometry.h"
#include "FoamText.h"
#include "FoamTopology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace foam
{

const char* T1ScheduleName(T1Schedule s)
{
  return s == T1Schedule::Batch ? "batch" : "each-iteration";
}

bool ParseT1Schedule(const std::string& text, T1Schedule& out)
{
  if (text == "batch")
  {
    out = T1Schedule::Batch;
    return true;
  }
  if (text == "each-iteration")
  {
    out = T1Schedule::EachIteration;
    return true;
  }
  return false;
}

T1Policy::T1Policy(const T1Options& options, const Mesh& m, double gamma)
  : Options(options)
  , Gamma(gamma)
  , LastLength(m.NumberOfFilms())
  , StartLength(m.NumberOfFilms())
  , Shrinks(m.NumberOfFilms(), 0)
  , FlipsOf(m.NumberOfFilms(), 0)
  , BornAt(m.NumberOfFilms(), -1000000)
{
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    this->LastLength[e] = this->Length(m, e);
    this->StartLength[e] = this->LastLength[e];
  }
}

double T1Policy::Length(const Mesh& m, Index e) const
{
  const Vec2 c = m.Chord(2 * e);
  return Norm(c);
}

bool T1Policy::Due(Index e, double length) const
{
  // Hysteresis: a film that a flip made flips back only below half the distance.
  const double threshold = this->FlipsOf[e] > 0 ? 0.5 * this->Options.distance : this->Options.distance;
  // Batch: a film below half the distance, or one that this solve (or its flip) has shortened
  // by a fifth of the distance; a short film at rest (e.g. one that a flip of an earlier
  // solve made, which relaxed to 0.9 T_dist) does not flip back and forth from solve to solve.
  if (this->Options.schedule != T1Schedule::Batch || length < 0.5 * this->Options.distance)
  {
    return length < threshold;
  }
  return length < threshold && length < this->StartLength[e] - ShrinkFraction * this->Options.distance;
}

bool T1Policy::TryFlip(Mesh& m, Index e, int iteration)
{
  this->BornAt[e] = iteration;
  if (this->FlipsOf[e] >= MaxFlipsPerFilm)
  {
    ++this->RefusedCount; // it flipped back and forth: it stays
    return false;
  }
  const Index around[4] = { m.Face(2 * e), m.Face(2 * e + 1),
    m.Face(m.NextAround(m.NextAround(2 * e))), m.Face(m.NextAround(m.NextAround(2 * e + 1))) };
  const bool batch = this->Options.schedule == T1Schedule::Batch;
  auto simple = [&]() {
    for (Index f : around)
    {
      if (!m.IsGhost(f) && !(std::abs(CellTurning(m, f) - 2.0 * Pi) < Pi))
      {
        return false;
      }
    }
    return true;
  };
  for (double scale : { 1.0, 0.5, 2.0 })
  {
    const double length = scale * this->Options.newLength * this->Options.distance;
    T1Undo undo;
    if (T1Flip(m, e, length, &undo) != T1Refusal::Done)
    {
      break;
    }
    // Batch: the films that moved keep their curvature (the pressures did not change): each
    // bulge from Laplace's law over its new chord, on its branch, the new film's too; if that
    // tangles a cell, the five films straight. (The earlier rule keeps the neighbours' bulges
    // and a straight new film.)
    bool ok = simple();
    if (batch && this->Gamma > 0.0)
    {
      for (Index f : undo.film5)
      {
        const Vec2 c = m.Chord(2 * f);
        const double L = Norm(c);
        const double dp = m.cells[m.Face(2 * f)].pressure - m.cells[m.Face(2 * f + 1)].pressure;
        const double sine = std::max(-1.0, std::min(1.0, L * dp / (4.0 * this->Gamma)));
        const double minor = std::asin(sine);
        m.bulges[f] = std::abs(m.bulges[f]) > Pi / 2 ? (sine >= 0 ? Pi - minor : -Pi - minor) : minor;
      }
      ok = simple();
      if (!ok)
      {
        for (Index f : undo.film5)
        {
          m.bulges[f] = 0.0;
        }
        ok = simple();
      }
    }
    if (ok)
    {
      this->LastLength[e] = length;
      this->StartLength[e] = length;
      this->Shrinks[e] = 0;
      ++this->FlipCount;
      this->FlipBackCount += this->FlipsOf[e]++ > 0;
      return true;
    }
    UndoT1(m, undo); // that flip would tangle the cells
  }
  ++this->RefusedCount;
  return false;
}

int T1Policy::Update(Mesh& m, const IterationState& state, int limit)
{
  if (!this->Active())
  {
    return 0;
  }
  const Index films = m.NumberOfFilms();
  std::vector<std::pair<double, Index>> due;
  for (Index e = 0; e < films; ++e)
  {
    const double length = this->Length(m, e);
    const bool shrank = length < this->LastLength[e];
    this->Shrinks[e] = shrank ? this->Shrinks[e] + 1 : 0;
    this->LastLength[e] = length;
    if (!this->Due(e, length))
    {
      continue;
    }
    if (this->Options.schedule == T1Schedule::EachIteration)
    {
      // Only films seen shrinking in two successive iterations, and not just made.
      if (this->Shrinks[e] < 2 || state.iteration - this->BornAt[e] < this->Options.cooldown)
      {
        continue;
      }
    }
    if (this->Options.schedule == T1Schedule::Batch && !state.converged && !state.settled)
    {
      // Before convergence only the films that are collapsing (or all shrinking ones when the
      // solve is stuck): their topology has no equilibrium with them.
      // (A stall right after a batch is the batch's: the residual has only just jumped.) A film
      // that has collapsed (CollapsedFraction) flips whether it still shrinks or not.
      const bool stuck = state.stalled && state.iteration - this->LastBatch > 2;
      const double shrinkLimit = (stuck ? 1.0 : CollapsingFraction) * this->Options.distance;
      const bool collapsed = length < CollapsedFraction * this->Options.distance;
      if (!(shrank && length < shrinkLimit) && !collapsed)
      {
        continue;
      }
    }
    due.emplace_back(length, e);
  }
  if (due.empty())
  {
    return 0;
  }
  // Shortest first; a flip moves its neighbours' junctions, so each film is checked again.
  std::sort(due.begin(), due.end());
  int flipped = 0;
  this->Flipped.clear();
  for (const auto& [length, e] : due)
  {
    (void)length;
    if (flipped >= limit)
    {
      break;
    }
    if (!this->Due(e, this->Length(m, e)))
    {
      continue;
    }
    if (this->Options.schedule == T1Schedule::EachIteration && this->FlipsOf[e] >= 2)
    {
      // The earlier rule: a film that flipped and flipped back stays.
      ++this->RefusedCount;
      this->BornAt[e] = state.iteration;
      continue;
    }
    if (this->TryFlip(m, e, state.iteration))
    {
      ++flipped;
      this->Flipped.push_back(e);
    }
  }
  if (flipped > 0)
  {
    ++this->BatchCount;
    this->LastBatch = state.iteration;
    if (state.converged || state.settled)
    {
      this->LargestConverged = std::max(this->LargestConverged, flipped);
    }
  }
  return flipped;
}

bool T1Policy::Repair(Mesh& m, Index v, int iteration, int flipsBefore)
{
  std::vector<std::pair<double, Index>> films;
  Index h = m.junctions[v].halfEdge;
  for (int k = 0; k < 3; ++k)
  {
    films.emplace_back(this->Length(m, Mesh::FilmOf(h)), Mesh::FilmOf(h));
    h = m.NextAround(h);
  }
  std::sort(films.begin(), films.end());
  for (const auto& [length, e] : films)
  {
    (void)length;
    if (this->FlipsOf[e] < std::min(flipsBefore, 2) && this->TryFlip(m, e, iteration))
    {
      return true;
    }
  }
  return false;
}

int T1Policy::RemoveSmallCells(Mesh& m, int iteration)
{
  if (!(this->Options.t2Area > 0.0))
  {
    return 0;
  }
  const auto small = SmallCells(m, this->Options.t2Area);
  if (small.empty())
  {
    return 0;
  }
  // The films by their keys (a key that two films share is nobody's).
  std::map<std::array<std::int64_t, 4>, Index> before;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const auto [at, added] = before.emplace(FilmCells(m, e), e);
    if (!added)
    {
      at->second = None;
    }
  }
  std::vector<char> flipped(m.NumberOfFilms(), 0);
  for (Index e : this->Flipped)
  {
    flipped[e] = 1;
  }
  int removed = 0;
  std::vector<std::int64_t> touched, neighbours;
  for (const auto& [area, id] : small)
  {
    (void)area;
    const Index f = FindCell(m, id);
    if (f == None)
    {
      continue;
    }
    const int sides = m.Sides(f);
    if (RemoveCell(m, f, &neighbours) == RemovalRefusal::Done)
    {
      ++removed;
      ++(sides == 2 ? this->LensCount : this->T2Count);
      touched.insert(touched.end(), neighbours.begin(), neighbours.end());
    }
  }
  if (removed == 0)
  {
    return 0;
  }
  const Index films = m.NumberOfFilms();
  std::vector<double> lastLength(films), startLength(films);
  std::vector<int> shrinks(films, 0), flipsOf(films, 0), bornAt(films, iteration);
  std::vector<Index> renumbered;
  std::vector<char> listed(films, 0);
  for (Index e = 0; e < films; ++e)
  {
    const auto at = before.find(FilmCells(m, e));
    const Index old = at == before.end() ? None : at->second;
    if (old == None)
    {
      lastLength[e] = startLength[e] = this->Length(m, e); // a film whose cells changed
      continue;
    }
    lastLength[e] = this->LastLength[old];
    startLength[e] = this->StartLength[old];
    shrinks[e] = this->Shrinks[old];
    flipsOf[e] = this->FlipsOf[old];
    bornAt[e] = this->BornAt[old];
    if (flipped[old])
    {
      renumbered.push_back(e);
      listed[e] = 1;
    }
  }
  for (std::int64_t id : touched)
  {
    const Index f = FindCell(m, id);
    if (f == None)
    {
      continue;
    }
    const Index start = m.cells[f].halfEdge;
    Index h = start;
    do
    {
      const Index e = Mesh::FilmOf(h);
      if (!listed[e])
      {
        renumbered.push_back(e);
        listed[e] = 1;
      }
      h = m.Next(h);
    } while (h != start);
  }
  this->LastLength = std::move(lastLength);
  this->StartLength = std::move(startLength);
  this->Shrinks = std::move(shrinks);
  this->FlipsOf = std::move(flipsOf);
  this->BornAt = std::move(bornAt);
  this->Flipped = std::move(renumbered);
  return removed;
}

std::string T1Policy::Stuck(const Mesh& m) const
{
  if (!this->Active())
  {
    return {};
  }
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const double length = this->Length(m, e);
    if (length < 1e-3 * this->Options.distance)
    {
      const T1Refusal why = CheckT1(m, e);
      if (why != T1Refusal::Done || this->FlipsOf[e] >= MaxFlipsPerFilm)
      {
        return Cat("film ", e, " between junctions ", m.Origin(2 * e), " and ", m.Dest(2 * e),
          " has collapsed to ", length, " and cannot flip (",
          why != T1Refusal::Done ? T1RefusalName(why) : "it has flipped too often", ")");
      }
    }
  }
  return {};
}

} // namespace foam
