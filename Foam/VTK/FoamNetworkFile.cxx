#include "FoamNetworkFile.h"

#include "FoamText.h"

#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace foam
{

namespace
{
bool Fail(std::string* error, const std::string& msg)
{
  if (error)
  {
    *error = msg;
  }
  return false;
}

/** Collects VTK error and warning messages instead of printing them. */
class MessageCollector : public vtkCommand
{
public:
  static MessageCollector* New() { return new MessageCollector; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::ErrorEvent && this->First.empty() && data)
    {
      std::string s = static_cast<const char*>(data);
      // VTK messages span lines ("ERROR: In file, line N\nclass (ptr): text"); keep the text.
      const auto colon = s.rfind("): ");
      if (colon != std::string::npos)
      {
        s = s.substr(colon + 3);
      }
      while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
      {
        s.pop_back();
      }
      for (char& c : s)
      {
        if (c == '\n')
        {
          c = ' ';
        }
      }
      this->First = s;
    }
    if (event == vtkCommand::ErrorEvent)
    {
      this->Errors++;
    }
  }
  std::string First;
  int Errors = 0;
};

/** Turns VTK's global message display off for the lifetime of the object. */
struct QuietVTK
{
  QuietVTK()
    : Was(vtkObject::GetGlobalWarningDisplay())
  {
    vtkObject::GlobalWarningDisplayOff();
  }
  ~QuietVTK() { vtkObject::SetGlobalWarningDisplay(this->Was); }
  int Was;
};

std::string TemporaryName(const std::string& path)
{
  std::random_device rd;
  return Cat(path, ".tmp-", ::getpid(), "-", rd() % 1000000);
}
} // namespace

bool WritePolyDataFile(vtkPolyData* data, const std::string& path, std::string* error)
{
  if (path.empty())
  {
    return Fail(error, "no output file name");
  }
  const std::string tmp = TemporaryName(path);
  QuietVTK quiet;
  vtkNew<MessageCollector> messages;
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->AddObserver(vtkCommand::ErrorEvent, messages);
  writer->SetInputData(data);
  writer->SetFileName(tmp.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  writer->SetHeaderTypeToUInt64();
  const int ok = writer->Write();
  if (!ok || messages->Errors > 0)
  {
    std::remove(tmp.c_str());
    return Fail(error, Cat("cannot write ", path, ": ",
      messages->First.empty() ? "the writer failed" : messages->First));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    return Fail(error, Cat("cannot write ", path, ": renaming the finished file failed"));
  }
  return true;
}

vtkSmartPointer<vtkPolyData> ReadPolyDataFile(const std::string& path, std::string* error)
{
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
  {
    Fail(error, Cat("cannot read ", path, ": no such file"));
    return nullptr;
  }
  if (!S_ISREG(st.st_mode))
  {
    Fail(error, Cat("cannot read ", path, ": not a regular file"));
    return nullptr;
  }
  {
    std::ifstream in(path);
    if (!in)
    {
      Fail(error, Cat("cannot read ", path, ": permission denied"));
      return nullptr;
    }
  }
  QuietVTK quiet;
  vtkNew<MessageCollector> messages;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->AddObserver(vtkCommand::ErrorEvent, messages);
  if (!reader->CanReadFile(path.c_str()))
  {
    Fail(error, Cat("cannot read ", path, ": not a VTK XML PolyData (.vtp) file"));
    return nullptr;
  }
  reader->SetFileName(path.c_str());
  reader->Update();
  if (messages->Errors > 0)
  {
    Fail(error, Cat("cannot read ", path, ": ", messages->First));
    return nullptr;
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(reader->GetOutput());
  return out;
}

bool WriteNetworkFile(
  const Mesh& mesh, const std::string& path, std::string* error, const PolyDataOptions& options)
{
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(mesh, options);
  return WritePolyDataFile(pd, path, error);
}

bool ReadNetworkFile(const std::string& path, Mesh& out, std::string* error)
{
  vtkSmartPointer<vtkPolyData> pd = ReadPolyDataFile(path, error);
  if (!pd)
  {
    return false;
  }
  std::string why;
  if (!PolyDataToMesh(pd, out, &why))
  {
    return Fail(error, Cat(path, ": ", why));
  }
  return true;
}

} // namespace foam
