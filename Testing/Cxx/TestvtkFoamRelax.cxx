// vtkFoamRelax: any polygon network through a pipeline to its equilibrium, checked by the
// equilibrium's own identities (120 degrees, target areas, Laplace-Young) on the output.
#include "FoamEquilibrium.h"
#include "FoamNewton.h"
#include "FoamPolyData.h"
#include "vtkFoamGenerator.h"
#include "vtkFoamRelax.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include "vtkFoamTestUtilities.h"

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using foamtest::ErrorCounter;

double Field(vtkPolyData* pd, const char* name)
{
  vtkDataArray* a = pd->GetFieldData()->GetArray(name);
  return a ? a->GetComponent(0, 0) : NAN;
}
} // namespace

TEST(vtkFoamRelax, RelaxesOurNetworksAndPlainPolygons)
{
  for (int boundary : { vtkFoamGenerator::FREE, vtkFoamGenerator::PERIODIC })
  {
    SCOPED_TRACE(boundary);
    vtkNew<vtkFoamGenerator> generator;
    generator->SetNumberOfCells(200);
    generator->SetSeed(5);
    generator->SetBoundary(boundary);
    generator->Update();
    // Our network, and the same polygons without our arrays (what another program writes).
    vtkNew<vtkPolyData> plain;
    plain->SetPoints(generator->GetOutput()->GetPoints());
    plain->SetPolys(foam::StripsAsPolygons(generator->GetOutput(), nullptr)->GetPolys());
    for (vtkPolyData* input : { generator->GetOutput(), plain.GetPointer() })
    {
      vtkNew<vtkFoamRelax> relax;
      relax->SetInputData(input);
      relax->Update();
      vtkPolyData* out = relax->GetOutput();
      EXPECT_EQ(Field(out, "FoamRelaxConverged"), 1.0);
      EXPECT_EQ(Field(out, "FoamGamma"), 0.00025);
      foam::Mesh m;
      std::string err;
      ASSERT_TRUE(foam::PolyDataToMesh(out, m, &err)) << err;
      EXPECT_EQ(m.IsPeriodic(), boundary == vtkFoamGenerator::PERIODIC);
      EXPECT_EQ(m.NumberOfCells(), 200);
      // The equilibrium identities on what came out.
      foam::SolveOptions o;
      o.gamma = 0.00025;
      const foam::EquilibriumReport check = foam::Measure(m, o);
      EXPECT_LT(check.maxAreaError, 1e-9);
      // The filter's tolerance (radians) against the largest angle error (degrees).
      EXPECT_LE(check.maxAngleError * 3.14159265358979323846 / 180.0, relax->GetAngleTolerance());
      EXPECT_TRUE(check.converged) << check.ToString();
      // Plain polygons keep their areas (of the polygons as given, arcs sampled) as the targets.
      if (input == plain.GetPointer())
      {
        vtkDataArray* target = out->GetCellData()->GetArray("TargetArea");
        vtkNew<vtkIdList> ids;
        for (vtkIdType c = 0; c < 200; ++c)
        {
          plain->GetPolys()->GetCellAtId(c, ids);
          double twice = 0.0;
          for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
          {
            double a[3], b[3];
            plain->GetPoint(ids->GetId(k), a);
            plain->GetPoint(ids->GetId((k + 1) % ids->GetNumberOfIds()), b);
            twice += a[0] * b[1] - a[1] * b[0];
          }
          EXPECT_NEAR(target->GetComponent(c, 0), 0.5 * std::abs(twice), 1e-12) << c;
        }
      }
    }
  }
}

TEST(vtkFoamRelax, RefusesWhatIsNoFoamWithOneError)
{
  // Four squares around one point: a 4-valent junction.
  vtkNew<vtkPoints> pts;
  for (int j = 0; j < 3; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      pts->InsertNextPoint(i, j, 0.0);
    }
  }
  vtkNew<vtkCellArray> polys;
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      const vtkIdType q[4] = { 3 * j + i, 3 * j + i + 1, 3 * (j + 1) + i + 1, 3 * (j + 1) + i };
      polys->InsertNextCell(4, q);
    }
  }
  vtkNew<vtkPolyData> squares;
  squares->SetPoints(pts);
  squares->SetPolys(polys);
  vtkNew<vtkFoamRelax> relax;
  vtkNew<ErrorCounter> errors;
  relax->AddObserver(vtkCommand::ErrorEvent, errors);
  relax->SetInputData(squares);
  relax->Update();
  EXPECT_EQ(errors->Count, 1);
  EXPECT_NE(errors->Last.find("not a trivalent network"), std::string::npos) << errors->Last;
  EXPECT_EQ(relax->GetOutput()->GetNumberOfCells(), 0);
  // Impossible parameters.
  vtkNew<vtkFoamGenerator> generator;
  generator->SetNumberOfCells(50);
  relax->SetInputConnection(generator->GetOutputPort());
  relax->SetGamma(-1.0);
  relax->Update();
  EXPECT_EQ(errors->Count, 2);
  EXPECT_NE(errors->Last.find("Gamma"), std::string::npos) << errors->Last;
}
