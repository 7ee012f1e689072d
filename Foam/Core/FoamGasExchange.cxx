#include "FoamGasExchange.h"

#include "FoamGeometry.h"
#include "FoamText.h"

#include <cmath>

namespace foam
{

const char* GasModelName(GasModel g)
{
  switch (g)
  {
    case GasModel::Imposed:
      return "imposed";
    case GasModel::Diffusion:
      return "diffusion";
    case GasModel::NoExchange:
      return "none";
  }
  return "?";
}

bool ParseGasModel(const std::string& text, GasModel& out)
{
  for (GasModel g : { GasModel::Imposed, GasModel::Diffusion, GasModel::NoExchange })
  {
    if (text == GasModelName(g))
    {
      out = g;
      return true;
    }
  }
  return false;
}

double GasFlux(const Mesh& m, Index f)
{
  double flux = 0.0;
  const Index start = m.cells[f].halfEdge;
  Index h = start;
  do
  {
    const Vec2 c = m.Chord(h);
    const double s = ArcLength(m.Bulge(h), Norm(c));
    flux += (m.cells[f].pressure - m.cells[m.Face(Mesh::Twin(h))].pressure) * s;
    h = m.Next(h);
  } while (h != start);
  return flux;
}

std::string GasExchange::Check() const
{
  if (!(std::isfinite(this->kappa) && this->kappa > 0.0))
  {
    return "kappa must be positive and finite";
  }
  return {};
}

double GasExchange::VonNeumannSlope(double gamma) const
{
  return this->model == GasModel::NoExchange ? 0.0 : (2.0 * Pi / 3.0) * gamma * this->kappa;
}

double GasExchange::TargetChange(const Mesh& m, Index f, double gamma, double dt) const
{
  if (m.IsGhost(f))
  {
    return 0.0;
  }
  switch (this->model)
  {
    case GasModel::NoExchange:
      return 0.0;
    case GasModel::Imposed:
      return (2.0 * Pi / 3.0) * gamma * this->kappa * (m.Sides(f) - 6) * dt;
    case GasModel::Diffusion:
      return -this->kappa * GasFlux(m, f) * dt;
  }
  return 0.0;
}

void GasExchange::TargetChanges(
  const Mesh& m, double gamma, double dt, std::vector<double>& out) const
{
  out.assign(m.NumberOfFaces(), 0.0);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    out[f] = this->TargetChange(m, f, gamma, dt);
  }
}

std::string GasExchange::Describe() const
{
  return this->model == GasModel::NoExchange ? std::string("none")
                                             : Cat(this->Name(), " (kappa ", this->kappa, ")");
}

} // namespace foam
