#include "vtkFoamNetworkStatistics.h"

#include "FoamCellNetworkVTK.h"
#include "FoamStatisticsTables.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkFoamNetworkStatistics);

vtkFoamNetworkStatistics::vtkFoamNetworkStatistics()
  : Gamma(std::numeric_limits<double>::quiet_NaN())
  , Kappa(std::numeric_limits<double>::quiet_NaN())
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(3);
}

int vtkFoamNetworkStatistics::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkFoamNetworkStatistics::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 2 ? "vtkPolyData" : "vtkTable");
  return 1;
}

int vtkFoamNetworkStatistics::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkTable* sides = vtkTable::GetData(outputVector, 0);
  vtkTable* summary = vtkTable::GetData(outputVector, 1);
  vtkPolyData* cells = vtkPolyData::GetData(outputVector, 2);
  if (!input || !sides || !summary || !cells)
  {
    vtkErrorMacro("Missing input or output.");
    return 0;
  }
  foam::CellNetwork net;
  std::string error;
  this->UpdateProgress(0.0);
  if (!foam::NetworkFromPolyData(input, net, &error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  this->UpdateProgress(0.5);
  foam::StatisticsOptions o;
  o.includeBoundary = this->IncludeBoundary;
  const foam::NetworkStatistics s = foam::ComputeStatistics(net, o);
  sides->ShallowCopy(foam::SidesTable(s));
  vtkSmartPointer<vtkTable> table = foam::NewSummaryTable();
  foam::AddNetworkSummary(table, s);
  auto field = [&](const char* name) {
    vtkDataArray* a = input->GetFieldData()->GetArray(name);
    return a && a->GetNumberOfTuples() == 1 ? a->GetTuple1(0) : std::nan("");
  };
  const double gamma = !(this->Gamma > 0.0) ? field("FoamGamma") : this->Gamma;
  const double kappa = !(this->Kappa > 0.0) ? field("FoamKappa") : this->Kappa;
  if (net.hasPressures && gamma > 0.0 && kappa > 0.0)
  {
    foam::AddVonNeumannSummary(table, foam::ComputeInstantaneousVonNeumann(net, gamma, kappa, o));
  }
  summary->ShallowCopy(table);
  cells->ShallowCopy(input);
  if (cells->GetNumberOfCells() == net.Cells())
  {
    vtkNew<vtkIntArray> n;
    n->SetName("Sides");
    vtkNew<vtkUnsignedCharArray> b;
    b->SetName("BoundaryCell");
    for (foam::Index c = 0; c < net.Cells(); ++c)
    {
      n->InsertNextValue(net.Sides(c));
      b->InsertNextValue(net.IsBoundary(c) ? 1 : 0);
    }
    cells->GetCellData()->AddArray(n);
    cells->GetCellData()->AddArray(b);
    if (net.hasPressures && gamma > 0.0 && kappa > 0.0)
    {
      // Cell by cell: -kappa sum_j (p_i - p_j) s_ij beside (2 pi/3) gamma kappa (n - 6).
      vtkNew<vtkDoubleArray> rate, law;
      rate->SetName("VonNeumannRate");
      law->SetName("VonNeumannLaw");
      for (foam::Index c = 0; c < net.Cells(); ++c)
      {
        rate->InsertNextValue(-kappa * net.flux[c]);
        law->InsertNextValue(2.0 * 3.14159265358979323846 / 3.0 * gamma * kappa * (net.Sides(c) - 6));
      }
      cells->GetCellData()->AddArray(rate);
      cells->GetCellData()->AddArray(law);
    }
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkFoamNetworkStatistics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IncludeBoundary: " << (this->IncludeBoundary ? "on" : "off") << "\n";
  os << indent << "Gamma: " << this->Gamma << "\n";
  os << indent << "Kappa: " << this->Kappa << "\n";
}
