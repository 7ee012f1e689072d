#include "vtkFoamGenerator.h"

#include "FoamGenerators.h"
#include "FoamPolyData.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkFoamGenerator);

vtkFoamGenerator::vtkFoamGenerator()
{
  this->SetNumberOfInputPorts(0);
}

int vtkFoamGenerator::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!output)
  {
    vtkErrorMacro("No output.");
    return 0;
  }
  foam::GeneratorOptions o;
  o.kind = static_cast<foam::NetworkKind>(this->Kind);
  o.boundary = this->Boundary == PERIODIC ? foam::Boundary::Periodic : foam::Boundary::Free;
  o.cells = this->NumberOfCells;
  o.seed = static_cast<std::uint64_t>(this->Seed);
  o.lloyd = this->LloydIterations;
  o.polydispersity = this->Polydispersity;
  o.areaRatio = this->AreaRatio;
  o.sides = this->Sides;
  o.ghostPressure = this->GhostPressure;
  o.gamma = this->Gamma;
  foam::Mesh mesh;
  std::string error;
  this->UpdateProgress(0.0);
  if (!foam::GenerateNetwork(o, mesh, &error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  this->UpdateProgress(0.8);
  output->ShallowCopy(foam::MeshToPolyData(mesh));
  this->UpdateProgress(1.0);
  return 1;
}

void vtkFoamGenerator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Kind: " << foam::NetworkKindName(static_cast<foam::NetworkKind>(this->Kind))
     << "\n";
  os << indent << "Boundary: " << (this->Boundary == PERIODIC ? "periodic" : "free") << "\n";
  os << indent << "NumberOfCells: " << this->NumberOfCells << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "LloydIterations: " << this->LloydIterations << "\n";
  os << indent << "Polydispersity: " << this->Polydispersity << "\n";
  os << indent << "AreaRatio: " << this->AreaRatio << "\n";
  os << indent << "Sides: " << this->Sides << "\n";
  os << indent << "GhostPressure: " << this->GhostPressure << "\n";
  os << indent << "Gamma: " << this->Gamma << "\n";
}
