#include "FoamCellNetwork.h"

#include "FoamCoarsening.h"
#include "FoamGeometry.h"

namespace foam
{

bool CellNetwork::IsBoundary(Index c) const
{
  for (Index n : this->neighbours[c])
  {
    if (n == Outside)
    {
      return true;
    }
  }
  return false;
}

CellNetwork NetworkFromMesh(const Mesh& m)
{
  CellNetwork net;
  net.periodic = m.IsPeriodic();
  net.hasPressures = true;
  std::vector<Index> index(m.NumberOfFaces(), CellNetwork::Outside);
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      index[f] = static_cast<Index>(net.id.size());
      net.id.push_back(m.cells[f].id);
    }
  }
  net.neighbours.resize(net.id.size());
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    const Index c = index[f];
    for (Index h : m.FaceHalfEdges(f))
    {
      net.neighbours[c].push_back(index[m.Face(Mesh::Twin(h))]);
    }
    net.area.push_back(CellArea(m, f));
    net.perimeter.push_back(CellPerimeter(m, f));
    net.pressure.push_back(m.cells[f].pressure);
    net.flux.push_back(GasFlux(m, f));
  }
  return net;
}

} // namespace foam
