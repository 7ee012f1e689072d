#include "FoamEnsemble.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace foam
{

const char* EnsembleClockName(EnsembleClock clock)
{
  switch (clock)
  {
    case EnsembleClock::AreaRatio:
      return "area-ratio";
    case EnsembleClock::CellRatio:
      return "cell-ratio";
    case EnsembleClock::Time:
      return "time";
    case EnsembleClock::Step:
      return "step";
  }
  return "?";
}

bool ParseEnsembleClock(const std::string& name, EnsembleClock& clock)
{
  for (EnsembleClock c :
    { EnsembleClock::AreaRatio, EnsembleClock::CellRatio, EnsembleClock::Time, EnsembleClock::Step })
  {
    if (name == EnsembleClockName(c))
    {
      clock = c;
      return true;
    }
  }
  return false;
}

EnsembleValue OverRuns(const std::vector<double>& values)
{
  EnsembleValue v;
  v.runs = static_cast<long long>(values.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty())
  {
    v.mean = v.error = nan;
    return v;
  }
  double sum = 0.0;
  for (double x : values)
  {
    sum += x;
  }
  v.mean = sum / values.size();
  if (values.size() < 2)
  {
    v.error = nan;
    return v;
  }
  double ss = 0.0;
  for (double x : values)
  {
    ss += (x - v.mean) * (x - v.mean);
  }
  v.error = std::sqrt(ss / (values.size() - 1.0) / values.size());
  return v;
}

namespace
{
double ClockOf(const SeriesStatistics& run, const ScalingRow& row, EnsembleClock clock)
{
  const ScalingRow& first = run.rows.front();
  switch (clock)
  {
    case EnsembleClock::AreaRatio:
      return first.meanArea > 0.0 ? row.meanArea / first.meanArea
                                  : std::numeric_limits<double>::quiet_NaN();
    case EnsembleClock::CellRatio:
      return row.cells > 0 ? double(first.cells) / double(row.cells)
                           : std::numeric_limits<double>::quiet_NaN();
    case EnsembleClock::Time:
      return row.time;
    case EnsembleClock::Step:
      return row.step;
  }
  return 0.0;
}

bool IsRatio(EnsembleClock clock)
{
  return clock == EnsembleClock::AreaRatio || clock == EnsembleClock::CellRatio;
}
} // namespace

EnsembleStatistics ComputeEnsemble(const std::vector<SeriesStatistics>& runs, const EnsembleOptions& o)
{
  EnsembleStatistics e;
  e.clock = o.clock;
  e.runs = static_cast<long long>(runs.size());
  // Every frame of every run on the clock.
  std::vector<std::vector<double>> clocks(runs.size());
  std::set<double> distinct;
  std::set<int> sides;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t r = 0; r < runs.size(); ++r)
  {
    for (const ScalingRow& row : runs[r].rows)
    {
      const double c = ClockOf(runs[r], row, o.clock);
      clocks[r].push_back(c);
      if (std::isfinite(c))
      {
        distinct.insert(c);
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
      for (const auto& [n, p] : row.p)
      {
        sides.insert(n);
      }
    }
  }
  // The bins: [edges[i], edges[i + 1]), the last one closed.
  std::vector<double> edges;
  if (o.bins <= 0 || distinct.size() < 2)
  {
    for (double c : distinct)
    {
      edges.push_back(c);
    }
  }
  else
  {
    const bool logarithmic = IsRatio(o.clock) && lo > 0.0;
    for (int i = 0; i <= o.bins; ++i)
    {
      const double f = double(i) / o.bins;
      edges.push_back(logarithmic ? lo * std::pow(hi / lo, f) : lo + (hi - lo) * f);
    }
    edges.back() = hi;
  }
  const bool exact = o.bins <= 0 || distinct.size() < 2;
  const std::size_t nb = exact ? edges.size() : edges.size() - 1;
  auto binOf = [&](double c) -> long {
    if (!std::isfinite(c))
    {
      return -1;
    }
    if (exact)
    {
      return std::lower_bound(edges.begin(), edges.end(), c) - edges.begin();
    }
    const long b = std::upper_bound(edges.begin(), edges.end(), c) - edges.begin() - 1;
    return std::min<long>(std::max<long>(b, 0), static_cast<long>(nb) - 1);
  };
  struct Sums
  {
    int frames = 0;
    double clock = 0, time = 0, cells = 0, used = 0, meanArea = 0, mu2 = 0;
    std::map<int, double> p;
  };
  std::vector<std::vector<double>> clock(nb), time(nb), cells(nb), used(nb), area(nb), mu2(nb);
  std::vector<std::map<int, std::vector<double>>> p(nb);
  for (std::size_t r = 0; r < runs.size(); ++r)
  {
    std::vector<Sums> sum(nb);
    for (std::size_t k = 0; k < runs[r].rows.size(); ++k)
    {
      const long b = binOf(clocks[r][k]);
      if (b < 0)
      {
        continue;
      }
      const ScalingRow& row = runs[r].rows[k];
      Sums& s = sum[b];
      ++s.frames;
      s.clock += clocks[r][k];
      s.time += row.time;
      s.cells += row.cells;
      s.used += row.used;
      s.meanArea += row.meanArea;
      s.mu2 += row.mu2;
      for (int n : sides)
      {
        const auto it = row.p.find(n);
        s.p[n] += it == row.p.end() ? 0.0 : it->second;
      }
    }
    for (std::size_t b = 0; b < nb; ++b)
    {
      const Sums& s = sum[b];
      if (s.frames == 0)
      {
        continue;
      }
      const double k = s.frames;
      clock[b].push_back(s.clock / k);
      time[b].push_back(s.time / k);
      cells[b].push_back(s.cells / k);
      used[b].push_back(s.used / k);
      area[b].push_back(s.meanArea / k);
      mu2[b].push_back(s.mu2 / k);
      for (const auto& [n, v] : s.p)
      {
        p[b][n].push_back(v / k);
      }
    }
  }
  for (std::size_t b = 0; b < nb; ++b)
  {
    if (clock[b].empty())
    {
      continue;
    }
    EnsembleRow row;
    row.clockLow = edges[b];
    row.clockHigh = exact ? edges[b] : edges[b + 1];
    row.runs = static_cast<long long>(clock[b].size());
    row.clock = OverRuns(clock[b]);
    row.time = OverRuns(time[b]);
    row.cells = OverRuns(cells[b]);
    row.used = OverRuns(used[b]);
    row.meanArea = OverRuns(area[b]);
    row.mu2 = OverRuns(mu2[b]);
    for (const auto& [n, v] : p[b])
    {
      row.p[n] = OverRuns(v);
    }
    e.rows.push_back(row);
  }
  std::vector<double> slopes, expected, t1, t2;
  for (const SeriesStatistics& run : runs)
  {
    if (run.rateFit.valid)
    {
      slopes.push_back(run.rateFit.slope);
    }
    if (run.expectedSlope > 0.0)
    {
      expected.push_back(run.expectedSlope);
    }
    if (run.rows.size() < 2)
    {
      continue;
    }
    const ScalingRow &first = run.rows.front(), &last = run.rows.back();
    const double lost = double(first.cells - last.cells);
    // The run's totals since its start (every frame written or not), else the steps' own counts.
    long long flips = last.t1Total - first.t1Total, removals = last.t2Total - first.t2Total;
    bool known = first.t1Total >= 0 && last.t1Total >= 0 && first.t2Total >= 0 && last.t2Total >= 0;
    if (!known)
    {
      known = true;
      flips = removals = 0;
      for (std::size_t k = 1; k < run.rows.size(); ++k)
      {
        known = known && run.rows[k].t1 >= 0 && run.rows[k].t2 >= 0;
        flips += run.rows[k].t1;
        removals += run.rows[k].t2;
      }
    }
    if (known && lost > 0.0)
    {
      t1.push_back(flips / lost);
      t2.push_back(removals / lost);
    }
  }
  e.vonNeumannSlope = OverRuns(slopes);
  e.expectedSlope = OverRuns(expected);
  e.t1PerVanished = OverRuns(t1);
  e.t2PerVanished = OverRuns(t2);
  return e;
}

} // namespace foam
