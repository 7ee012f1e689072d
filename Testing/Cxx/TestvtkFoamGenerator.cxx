// vtkFoamGenerator as a VTK source: same network as the core generator, through a pipeline.
#include "FoamGenerators.h"
#include "FoamPolyData.h"
#include "vtkFoamGenerator.h"

#include "vtkFoamTestUtilities.h"

#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <sstream>

namespace
{
using foamtest::ErrorCounter;
}

TEST(vtkFoamGenerator, ProducesTheCoreNetwork)
{
  vtkNew<vtkFoamGenerator> source;
  source->SetBoundary(vtkFoamGenerator::PERIODIC);
  source->SetNumberOfCells(400);
  source->SetSeed(21);
  source->SetLloydIterations(2);
  source->Update();
  vtkPolyData* out = source->GetOutput();
  ASSERT_EQ(out->GetNumberOfCells(), 400);
  foam::Mesh fromPipeline;
  std::string err;
  ASSERT_TRUE(foam::PolyDataToMesh(out, fromPipeline, &err)) << err;

  foam::GeneratorOptions o;
  o.boundary = foam::Boundary::Periodic;
  o.cells = 400;
  o.seed = 21;
  o.lloyd = 2;
  foam::Mesh direct;
  ASSERT_TRUE(foam::GenerateNetwork(o, direct, &err)) << err;
  std::string why;
  EXPECT_TRUE(foam::SameNetwork(direct, fromPipeline, &why)) << why;

  // Changing a parameter re-executes.
  source->SetSeed(22);
  source->Update();
  foam::Mesh other;
  ASSERT_TRUE(foam::PolyDataToMesh(source->GetOutput(), other, &err)) << err;
  EXPECT_FALSE(foam::SameNetwork(direct, other));
}

TEST(vtkFoamGenerator, ImpossibleParametersReportAnError)
{
  vtkNew<vtkFoamGenerator> source;
  vtkNew<ErrorCounter> errors;
  source->AddObserver(vtkCommand::ErrorEvent, errors);
  source->SetKind(vtkFoamGenerator::HONEYCOMB);
  source->SetBoundary(vtkFoamGenerator::PERIODIC);
  source->SetNumberOfCells(7);
  source->Update();
  EXPECT_GE(errors->Count, 1);
  EXPECT_NE(errors->Last.find("impossible"), std::string::npos) << errors->Last;
  EXPECT_EQ(source->GetOutput()->GetNumberOfCells(), 0);
}

TEST(vtkFoamGenerator, PrintSelfAndClamps)
{
  vtkNew<vtkFoamGenerator> source;
  source->SetKind(vtkFoamGenerator::FLOWER);
  source->SetSides(1); // clamped to 3
  EXPECT_EQ(source->GetSides(), 3);
  source->Update();
  EXPECT_EQ(source->GetOutput()->GetNumberOfCells(), 4);
  std::ostringstream s;
  source->PrintSelf(s, vtkIndent());
  for (const char* p : { "Kind: flower", "Boundary: free", "NumberOfCells: 1000", "Seed: 1",
         "LloydIterations: 0", "Polydispersity: 0", "AreaRatio: 1", "Sides: 3",
         "GhostPressure: 1", "Gamma: 0.00025" })
  {
    EXPECT_NE(s.str().find(p), std::string::npos) << p;
  }
}
