// Generates a small foam through the installed FoamVTK libraries and reads it back.
#include <FoamCellNetworkVTK.h>
#include <FoamGenerators.h>
#include <FoamRender.h>
#include <FoamPolyData.h>
#include <FoamStatistics.h>
#include <vtkFoamSource.h>
#include <FoamNetworkFile.h>
#include <FoamValidate.h>

#include <vtkPolyData.h>

#include <iostream>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: consumer FILE.vtp\n";
    return 2;
  }
  foam::GeneratorOptions o;
  o.cells = 50;
  foam::Mesh m, back;
  std::string err;
  if (!foam::GenerateNetwork(o, m, &err) || !foam::WriteNetworkFile(m, argv[1], &err) ||
    !foam::ReadNetworkFile(argv[1], back, &err) || !foam::SameNetwork(m, back, &err))
  {
    std::cerr << "consumer: " << err << "\n";
    return 1;
  }
  foam::CellNetwork net;
  if (!foam::NetworkFromPolyData(foam::MeshToPolyData(back), net, &err))
  {
    std::cerr << "consumer: " << err << "\n";
    return 1;
  }
  const foam::NetworkStatistics s = foam::ComputeStatistics(net);
  vtkFoamSource* source = vtkFoamSource::New();
  source->SetNumberOfCells(20);
  source->SetNumberOfSteps(2);
  source->UpdateTimeStep(2.0);
  const vtkIdType frameCells = source->GetOutput(0)->GetNumberOfCells();
  source->Delete();
  std::cout << "consumer: " << back.NumberOfCells() << " cells, " << foam::Validate(back).Summary()
            << ", mu2 " << s.mu2 << ", a coarsening frame of " << frameCells << " cells\n";
  if (frameCells <= 0 || !foam::RenderSVG(back, foam::RenderOptions(), std::string(argv[1]) + ".svg", &err))
  {
    std::cerr << "consumer: " << err << "\n";
    return 1;
  }
  return 0;
}
