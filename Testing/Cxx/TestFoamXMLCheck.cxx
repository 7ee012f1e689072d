// The check of a .vtp file before VTK parses it (FoamXMLCheck.h): every encoding VTK writes
// passes and reads back as the same network; each size a file can declare wrongly (the crashes of
// VTK 9.1's reader listed in issue 14) is refused in one line; and thousands of mutated files of
// every encoding are either refused in one line or read as consistent poly data (run under
// AddressSanitizer in the sanitizer tree, this is where a crash would show).
#include "FoamGenerators.h"
#include "FoamNetworkFile.h"
#include "FoamPolyData.h"
#include "FoamTestUtilities.h"
#include "FoamTimeSeries.h"
#include "FoamText.h"
#include "FoamValidate.h"
#include "FoamXMLCheck.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace foam;

namespace
{
struct Encoding
{
  std::string name;
  std::string bytes;
};

/** A 30-cell free Voronoi network (and a string array) written by VTK in every encoding. */
std::vector<Encoding> Encodings(const Mesh& m)
{
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(m);
  vtkNew<vtkStringArray> label; // as the frames' FoamGasModel
  label->SetName("Label");
  label->InsertNextValue("imposed");
  pd->GetFieldData()->AddArray(label);
  std::vector<Encoding> out;
  for (int mode : { 0, 1, 2, 3 }) // ascii, binary, appended raw, appended base64
  {
    for (bool zlib : { false, true })
    {
      for (bool large : { false, true })
      {
        if (mode == 0 && (zlib || large))
        {
          continue; // ascii has no header and no compression
        }
        vtkNew<vtkXMLPolyDataWriter> w;
        w->SetInputData(pd);
        w->WriteToOutputStringOn();
        if (mode == 0)
        {
          w->SetDataModeToAscii();
        }
        else if (mode == 1)
        {
          w->SetDataModeToBinary();
        }
        else
        {
          w->SetDataModeToAppended();
          w->SetEncodeAppendedData(mode == 3);
        }
        if (zlib)
        {
          w->SetCompressorTypeToZLib();
          w->SetBlockSize(1024); // several blocks per array
        }
        else
        {
          w->SetCompressorTypeToNone();
        }
        if (large)
        {
          w->SetHeaderTypeToUInt64();
        }
        else
        {
          w->SetHeaderTypeToUInt32();
        }
        w->Write();
        const char* modes[4] = { "ascii", "binary", "appended-raw", "appended-base64" };
        out.push_back({ Cat(modes[mode], zlib ? "-zlib" : "", large ? "-uint64" : "-uint32"),
          w->GetOutputString() });
      }
    }
  }
  return out;
}

Mesh Network()
{
  GeneratorOptions o;
  o.kind = NetworkKind::Voronoi;
  o.boundary = Boundary::Free;
  o.cells = 30;
  o.seed = 3;
  Mesh m;
  std::string err;
  EXPECT_TRUE(GenerateNetwork(o, m, &err)) << err;
  return m;
}

/** Reads bytes; if VTK took them, the cells must be consistent and the network valid or
 *  refused in one line. Returns "refused: ..." or "read". */
std::string Outcome(const std::string& bytes)
{
  std::string err;
  vtkSmartPointer<vtkPolyData> pd = ReadPolyDataBuffer(bytes, "mutant.vtp", &err);
  if (!pd)
  {
    EXPECT_FALSE(err.empty());
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    return "refused: " + err;
  }
  std::string why;
  EXPECT_TRUE(CheckPolyDataCells(pd, &why)) << why;
  Mesh m;
  if (PolyDataToMesh(pd, m, &why))
  {
    EXPECT_TRUE(Validate(m).Ok()) << foamtest::Problems(Validate(m));
  }
  else
  {
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  }
  return "read";
}

/** s with the first `attribute="..."` of a tag beginning with `tag` replaced by `with`
 *  (the whole attribute, e.g. `NumberOfStrips="-1"`, or "" to remove it). */
std::string ReplaceAttribute(
  std::string s, const std::string& tag, const std::string& attribute, const std::string& with)
{
  std::size_t t = s.find(tag);
  while (t != std::string::npos)
  {
    const std::size_t end = s.find('>', t);
    const std::size_t a = s.find(" " + attribute + "=\"", t);
    if (a != std::string::npos && a < end)
    {
      const std::size_t close = s.find('"', a + attribute.size() + 3);
      s.replace(a + 1, close + 1 - (a + 1), with);
      return s;
    }
    t = s.find(tag, t + 1);
  }
  return s;
}
} // namespace

TEST(FoamXMLCheck, EveryEncodingOfVTKPassesAndReadsBackTheSameNetwork)
{
  const Mesh m = Network();
  const std::vector<Encoding> encodings = Encodings(m);
  ASSERT_EQ(encodings.size(), 13u);
  for (const Encoding& e : encodings)
  {
    std::string err;
    EXPECT_TRUE(CheckPolyDataXML(e.bytes.data(), e.bytes.size(), &err)) << e.name << ": " << err;
    vtkSmartPointer<vtkPolyData> pd = ReadPolyDataBuffer(e.bytes, e.name, &err);
    ASSERT_TRUE(pd) << e.name << ": " << err;
    Mesh back;
    ASSERT_TRUE(PolyDataToMesh(pd, back, &err)) << e.name << ": " << err;
    EXPECT_EQ(back.NumberOfCells(), m.NumberOfCells()) << e.name;
    EXPECT_EQ(back.NumberOfJunctions(), m.NumberOfJunctions()) << e.name;
    for (Index v = 0; v < m.NumberOfJunctions(); ++v)
    {
      // ascii keeps about 10 significant digits
      EXPECT_NEAR(back.junctions[v].pos.x, m.junctions[v].pos.x, 1e-6) << e.name;
      EXPECT_NEAR(back.junctions[v].pos.y, m.junctions[v].pos.y, 1e-6)
        << e.name;
    }
  }
}

TEST(FoamXMLCheck, DeclaredSizesThatCrashedVTKAreRefused)
{
  // The inputs of issue 14 that crashed or hung VTK 9.1's reader, in every encoding.
  struct Mutation
  {
    const char* tag;
    const char* attribute;
    const char* with;
    const char* message;
  };
  const std::vector<Mutation> mutations = {
    { "<Piece", "NumberOfStrips", "NumberOfStrips=\"-1\"", "NumberOfStrips" },
    { "<DataArray", "NumberOfTuples", "NumberOfTuples=\"-1\"", "NumberOfTuples" },
    { "<Piece", "NumberOfPolys", "NumberOfPolys=\"4611686018427387904\"", "NumberOfPolys" },
    { "<DataArray", "NumberOfComponents", "NumberOfComponents=\"2147483648\"",
      "NumberOfComponents" },
    { "<DataArray", "type", "", "no type attribute" },
    { "<DataArray", "type", "type=\"Float65\"", "Float65" },
    { "<VTKFile", "type", "", "no type attribute" },
    { "<VTKFile", "type", "type=\"ImageData\"", "ImageData" },
  };
  for (const Encoding& e : Encodings(Network()))
  {
    for (const Mutation& mu : mutations)
    {
      const std::string bad = ReplaceAttribute(e.bytes, mu.tag, mu.attribute, mu.with);
      ASSERT_NE(bad, e.bytes) << e.name << ", " << mu.tag << " " << mu.with;
      const std::string got = Outcome(bad);
      EXPECT_EQ(got.rfind("refused: ", 0), 0u) << e.name << ", " << mu.tag << " " << mu.with;
      EXPECT_NE(got.find(mu.message), std::string::npos)
        << e.name << ", " << mu.tag << " " << mu.with << ": " << got;
    }
    // A changed header type: refused, or (uncompressed, where the sizes still fit) read as
    // consistent poly data; never a crash.
    if (e.name.find("uint64") != std::string::npos)
    {
      Outcome(ReplaceAttribute(e.bytes, "<VTKFile", "header_type", "header_type=\"UInt32\""));
    }
    else if (e.name.find("uint32") != std::string::npos && e.name.rfind("ascii", 0) != 0)
    {
      const std::string bad =
        ReplaceAttribute(e.bytes, "<VTKFile", "header_type", "header_type=\"UInt64\"");
      EXPECT_EQ(Outcome(bad).rfind("refused: ", 0), 0u) << e.name;
    }
  }
}

TEST(FoamXMLCheck, MutatedFilesAreRefusedInOneLineOrReadConsistently)
{
  // Byte flips, truncations, digits inserted into numbers and copied spans: every mutant is
  // either refused with one line or read as poly data whose cells are consistent. Deterministic.
  const int perEncoding = static_cast<int>(foamtest::Scaled(400, 150));
  std::mt19937_64 rng(14);
  int refused = 0, read = 0;
  for (const Encoding& e : Encodings(Network()))
  {
    for (int k = 0; k < perEncoding; ++k)
    {
      std::string s = e.bytes;
      const int kind = static_cast<int>(rng() % 4);
      const std::size_t at = rng() % s.size();
      if (kind == 0)
      {
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int i = 0; i < flips; ++i)
        {
          s[rng() % s.size()] = static_cast<char>(rng() % 256);
        }
      }
      else if (kind == 1)
      {
        s.resize(at);
      }
      else if (kind == 2)
      {
        // a digit (or a minus sign) into a number of the XML header
        const std::size_t q = s.find('"', at % std::min<std::size_t>(s.size(), 3000));
        if (q != std::string::npos && q + 1 < s.size())
        {
          const char* inserts[4] = { "9", "-", "99999999999", "0" };
          s.insert(q + 1, inserts[rng() % 4]);
        }
      }
      else
      {
        const std::size_t from = rng() % s.size();
        const std::size_t len = std::min<std::size_t>(rng() % 64, s.size() - from);
        s.insert(at, s.substr(from, len));
      }
      const std::string got = Outcome(s);
      (got == "read" ? read : refused)++;
      if (HasFailure())
      {
        FAIL() << e.name << " mutant " << k << " (kind " << kind << "): " << got;
      }
    }
  }
  // Both outcomes occur (a test that refused everything or nothing would check nothing).
  EXPECT_GT(refused, 0);
  EXPECT_GT(read, 0);
}

TEST(FoamXMLCheck, CellsOutsideThePointsAreRefused)
{
  auto square = [](vtkIdType last, double x) {
    vtkNew<vtkPoints> p;
    p->InsertNextPoint(0, 0, 0);
    p->InsertNextPoint(1, 0, 0);
    p->InsertNextPoint(1, 1, 0);
    p->InsertNextPoint(x, 1, 0);
    vtkNew<vtkCellArray> polys;
    const vtkIdType ids[4] = { 0, 1, 2, last };
    polys->InsertNextCell(4, ids);
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->SetPoints(p);
    pd->SetPolys(polys);
    return pd;
  };
  std::string err;
  EXPECT_TRUE(CheckPolyDataCells(square(3, 0.0), &err)) << err;
  EXPECT_FALSE(CheckPolyDataCells(square(4, 0.0), &err));
  EXPECT_NE(err.find("point id 4"), std::string::npos) << err;
  EXPECT_FALSE(CheckPolyDataCells(square(-1, 0.0), &err));
  EXPECT_FALSE(CheckPolyDataCells(square(3, std::numeric_limits<double>::quiet_NaN()), &err));
  EXPECT_NE(err.find("not finite"), std::string::npos) << err;
  // Offsets that decrease.
  vtkSmartPointer<vtkPolyData> pd = square(3, 0.0);
  vtkNew<vtkIdTypeArray> offsets;
  offsets->InsertNextValue(0);
  offsets->InsertNextValue(4);
  offsets->InsertNextValue(2);
  offsets->InsertNextValue(4);
  vtkNew<vtkIdTypeArray> connectivity;
  for (vtkIdType i : { 0, 1, 2, 3 })
  {
    connectivity->InsertNextValue(i);
  }
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  pd->SetPolys(polys);
  EXPECT_FALSE(CheckPolyDataCells(pd, &err));
  EXPECT_NE(err.find("offsets decrease"), std::string::npos) << err;
}

TEST(FoamXMLCheck, IndexRefusalsAreOneLine)
{
  // Found by FoamFuzzSeriesIndex: a .pvd whose bad timestep value holds a newline.
  std::vector<TimeSeriesWriter::Frame> frames;
  std::string err;
  EXPECT_FALSE(TimeSeriesWriter::ReadIndex(
    std::string(FOAMVTK_DATA_DIR) + "/Reader/crash-fuzz-index.pvd", frames, &err));
  EXPECT_NE(err.find("bad timestep"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
}
