#include "vtkFoamRelax.h"

#include "FoamFrame.h"
#include "FoamNewton.h"
#include "FoamPolyData.h"
#include "FoamValidate.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <cmath>
#include <string>

vtkStandardNewMacro(vtkFoamRelax);

vtkFoamRelax::vtkFoamRelax()
{
  this->SetNumberOfInputPorts(1);
}

int vtkFoamRelax::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkFoamRelax::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!input || !output)
  {
    vtkErrorMacro("No input or output.");
    return 0;
  }
  if (!(this->Gamma > 0.0) || !std::isfinite(this->Gamma) || !(this->T1Distance >= 0.0) ||
    !std::isfinite(this->T1Distance) || !(this->AreaTolerance > 0.0) ||
    !(this->AngleTolerance > 0.0))
  {
    vtkErrorMacro("Gamma, AreaTolerance and AngleTolerance must be positive and T1Distance not "
                  "negative.");
    return 0;
  }
  foam::Mesh mesh;
  std::string error;
  if (!foam::PolyDataToMesh(input, mesh, &error))
  {
    vtkErrorMacro("The input is not a foam network: " << error);
    return 0;
  }
  foam::NewtonOptions o = foam::NewtonOptions::For(foam::NewtonMethod::SaddlePoint);
  o.gamma = this->Gamma;
  o.areaTolerance = this->AreaTolerance;
  o.angleTolerance = this->AngleTolerance;
  o.maxIterations = this->MaximumIterations;
  o.t1.distance = this->T1Distance;
  const std::string unsolvable = foam::CheckSolvable(mesh, o);
  if (!unsolvable.empty())
  {
    vtkErrorMacro("No equilibrium can be sought: " << unsolvable);
    return 0;
  }
  this->UpdateProgress(0.0);
  const foam::EquilibriumReport r = foam::RelaxNewton(mesh, o);
  const foam::ValidationReport v = foam::Validate(mesh);
  if (!v.Ok())
  {
    vtkErrorMacro("The relaxation left an invalid network: " << v.Summary());
    return 0;
  }
  if (!r.converged)
  {
    vtkWarningMacro("Not converged (the state reached is produced): " << r.failure);
  }
  vtkSmartPointer<vtkPolyData> pd = foam::MeshToPolyData(mesh);
  vtkNew<vtkDoubleArray> gamma;
  gamma->SetName("FoamGamma");
  gamma->InsertNextValue(this->Gamma);
  pd->GetFieldData()->AddArray(gamma);
  foam::AddReportFieldData(pd, r);
  output->ShallowCopy(pd);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkFoamRelax::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Gamma: " << this->Gamma << "\n";
  os << indent << "T1Distance: " << this->T1Distance << "\n";
  os << indent << "AreaTolerance: " << this->AreaTolerance << "\n";
  os << indent << "AngleTolerance: " << this->AngleTolerance << "\n";
  os << indent << "MaximumIterations: " << this->MaximumIterations << "\n";
}
