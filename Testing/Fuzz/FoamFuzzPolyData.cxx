// libFuzzer target: the .vtp reader (foam::ReadPolyDataBuffer: FoamXMLCheck, then VTK's
// vtkXMLPolyDataReader, then the cell check) and the network built from what it read
// (foam::PolyDataToMesh, exact or from plain polygons or strips), and the films check of a
// series' films files (foam::CheckFilmsPolyData). Any input must give a one-line refusal
// or consistent data; a crash, a leak, undefined behaviour or a hang is a finding.
#include "FoamFrame.h"
#include "FoamNetworkFile.h"
#include "FoamPolyData.h"
#include "FoamValidate.h"
#include "FoamXMLCheck.h"

#include <vtkObject.h>
#include <vtkPolyData.h>

#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  vtkObject::GlobalWarningDisplayOff();
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::string error;
  vtkSmartPointer<vtkPolyData> pd = foam::ReadPolyDataBuffer(bytes, "input.vtp", &error);
  if (!pd)
  {
    if (error.empty() || error.find('\n') != std::string::npos)
    {
      std::fprintf(stderr, "refusal without a one-line reason: '%s'\n", error.c_str());
      std::abort();
    }
    return 0;
  }
  if (!foam::CheckPolyDataCells(pd, &error))
  {
    std::fprintf(stderr, "read inconsistent cells: %s\n", error.c_str());
    std::abort();
  }
  foam::Mesh mesh;
  if (foam::PolyDataToMesh(pd, mesh, &error) && !foam::Validate(mesh).Ok())
  {
    std::fprintf(stderr, "a network that PolyDataToMesh accepted is invalid\n");
    std::abort();
  }
  // The same data read as a films file (against the network, or an empty one).
  error.clear();
  if (!foam::CheckFilmsPolyData(pd, mesh, &error) &&
    (error.empty() || error.find('\n') != std::string::npos))
  {
    std::fprintf(stderr, "films refused without a one-line reason: '%s'\n", error.c_str());
    std::abort();
  }
  return 0;
}
