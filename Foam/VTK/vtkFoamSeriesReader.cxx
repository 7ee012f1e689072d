#include "vtkFoamSeriesReader.h"

#include "FoamNetworkFile.h"
#include "FoamTimeSeries.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>

vtkStandardNewMacro(vtkFoamSeriesReader);

struct vtkFoamSeriesReader::Index
{
  std::vector<foam::TimeSeriesWriter::Frame> frames;
  std::string folder;
};

vtkFoamSeriesReader::vtkFoamSeriesReader()
  : Frames(new Index)
{
  this->SetNumberOfInputPorts(0);
}

vtkFoamSeriesReader::~vtkFoamSeriesReader()
{
  this->SetFileName(nullptr);
}

int vtkFoamSeriesReader::GetNumberOfFrames() const
{
  return static_cast<int>(this->Frames->frames.size());
}

int vtkFoamSeriesReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName.");
    return 0;
  }
  std::string error;
  Index& index = *this->Frames;
  if (!foam::TimeSeriesWriter::ReadIndex(this->FileName, index.frames, &error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  if (index.frames.empty())
  {
    vtkErrorMacro(<< this->FileName << " lists no frame");
    return 0;
  }
  std::stable_sort(index.frames.begin(), index.frames.end(),
    [](const auto& a, const auto& b) { return a.time < b.time; });
  index.folder = foam::TimeSeriesWriter::FolderOf(this->FileName);
  std::vector<double> times;
  for (const auto& f : index.frames)
  {
    times.push_back(f.time);
  }
  vtkInformation* info = outputVector->GetInformationObject(0);
  info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), static_cast<int>(times.size()));
  const double range[2] = { times.front(), times.back() };
  info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

int vtkFoamSeriesReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* info = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const Index& index = *this->Frames;
  if (!output || index.frames.empty())
  {
    vtkErrorMacro("No output or no frames.");
    return 0;
  }
  std::size_t k = 0;
  if (info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    const double t = info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    while (k + 1 < index.frames.size() && index.frames[k + 1].time <= t)
    {
      ++k;
    }
  }
  std::string error;
  vtkSmartPointer<vtkPolyData> frame =
    foam::ReadPolyDataFile(index.folder + "/" + index.frames[k].file, &error);
  if (!frame)
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  output->ShallowCopy(frame);
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), index.frames[k].time);
  return 1;
}

void vtkFoamSeriesReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Frames: " << this->GetNumberOfFrames() << "\n";
}
