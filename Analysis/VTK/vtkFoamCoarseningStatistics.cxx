#include "vtkFoamCoarseningStatistics.h"

#include "FoamCellNetworkVTK.h"
#include "FoamStatisticsTables.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTable.h>

#include <cmath>

vtkStandardNewMacro(vtkFoamCoarseningStatistics);

struct vtkFoamCoarseningStatistics::Internals
{
  std::vector<double> times;
  std::size_t current = 0;
  std::unique_ptr<foam::SeriesAccumulator> accumulator;
};

vtkFoamCoarseningStatistics::vtkFoamCoarseningStatistics()
  : State(new Internals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(3);
}

vtkFoamCoarseningStatistics::~vtkFoamCoarseningStatistics() = default;

int vtkFoamCoarseningStatistics::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkFoamCoarseningStatistics::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  this->State->times.clear();
  if (in->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const double* t = in->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    this->State->times.assign(t, t + in->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  for (int port = 0; port < 3; ++port)
  {
    vtkInformation* out = outputVector->GetInformationObject(port);
    out->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    out->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  }
  return 1;
}

int vtkFoamCoarseningStatistics::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  if (!this->State->times.empty())
  {
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(),
      this->State->times[std::min(this->State->current, this->State->times.size() - 1)]);
  }
  return 1;
}

int vtkFoamCoarseningStatistics::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& s = *this->State;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  if (!input)
  {
    vtkErrorMacro("No input.");
    return 0;
  }
  if (s.current == 0)
  {
    foam::StatisticsOptions o;
    o.includeBoundary = this->IncludeBoundary;
    s.accumulator.reset(new foam::SeriesAccumulator(o));
  }
  foam::SeriesFrame frame;
  std::string error;
  const double requested = s.times.empty() ? 0.0 : s.times[s.current];
  if (!foam::SeriesFrameFromPolyData(input, requested, frame, &error))
  {
    vtkErrorMacro(<< "frame " << s.current << ": " << error);
    s.current = 0;
    request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
    return 0;
  }
  s.accumulator->Add(frame); // a repeated frame (a run that ended early) is ignored
  ++s.current;
  this->UpdateProgress(s.times.empty() ? 1.0 : double(s.current) / s.times.size());
  if (s.current < s.times.size())
  {
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return 1;
  }
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  s.current = 0;
  const foam::SeriesStatistics result = s.accumulator->Result();
  vtkTable::GetData(outputVector, 0)->ShallowCopy(foam::ScalingTable(result));
  vtkTable::GetData(outputVector, 1)->ShallowCopy(foam::VonNeumannTable(result));
  vtkSmartPointer<vtkTable> summary = foam::NewSummaryTable();
  foam::AddSeriesSummary(summary, result);
  vtkTable::GetData(outputVector, 2)->ShallowCopy(summary);
  return 1;
}

void vtkFoamCoarseningStatistics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IncludeBoundary: " << (this->IncludeBoundary ? "on" : "off") << "\n";
}
