// vtkFoamSource: time steps, the same frames in any order, the cache, the films port, errors,
// and a pipeline written as a time series.
#include "vtkFoamSource.h"

#include "FoamCoarsening.h"
#include "FoamEquilibrium.h"
#include "FoamGeometry.h"
#include "FoamFrame.h"
#include "FoamNetworkFile.h"
#include "FoamPolyData.h"
#include "FoamTimeSeries.h"
#include "FoamValidate.h"

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTypeInt64Array.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <unistd.h>

namespace
{
foam::Mesh Frame(vtkFoamSource* s, double t)
{
  EXPECT_TRUE(s->UpdateTimeStep(t));
  foam::Mesh m;
  std::string err;
  EXPECT_TRUE(foam::PolyDataToMesh(s->GetOutput(0), m, &err)) << err;
  return m;
}

double Field(vtkPolyData* pd, const char* name)
{
  vtkDataArray* a = pd->GetFieldData()->GetArray(name);
  return a ? a->GetTuple1(0) : std::nan("");
}

void Configure(vtkFoamSource* s)
{
  s->SetNumberOfCells(80);
  s->SetSeed(4);
  s->SetKappa(60.0);
  s->SetNumberOfSteps(12);
}

/** Counts VTK error events of an object (and keeps them off the terminal). */
struct ErrorCounter
{
  int errors = 0;
  vtkNew<vtkCallbackCommand> command;
  explicit ErrorCounter(vtkObject* o)
  {
    this->command->SetClientData(this);
    this->command->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      ++static_cast<ErrorCounter*>(self)->errors;
    });
    o->AddObserver(vtkCommand::ErrorEvent, this->command);
  }
};
} // namespace

TEST(vtkFoamSource, AnnouncesItsTimeSteps)
{
  vtkNew<vtkFoamSource> s;
  s->SetNumberOfSteps(20);
  s->SetTimeStep(2.0);
  s->UpdateInformation();
  vtkInformation* info = s->GetOutputInformation(0);
  ASSERT_TRUE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  ASSERT_EQ(info->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 21);
  const double* t = info->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[20], 40.0);
  const double* range = info->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  EXPECT_EQ(range[1], 40.0);
  EXPECT_EQ(s->GetOutputInformation(1)->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 21);
}

TEST(vtkFoamSource, SameFramesInAnyOrderAndEachStepComputedOnce)
{
  vtkNew<vtkFoamSource> straight;
  Configure(straight);
  std::vector<foam::Mesh> frames;
  for (int k = 0; k <= 12; ++k)
  {
    frames.push_back(Frame(straight, k));
    EXPECT_EQ(Field(straight->GetOutput(0), "FoamStep"), k);
    EXPECT_EQ(Field(straight->GetOutput(0), "FoamTime"), k);
    EXPECT_TRUE(foam::Validate(frames.back()).Ok());
  }
  EXPECT_EQ(straight->GetStepsComputed(), 12);
  EXPECT_LT(frames.back().NumberOfCells(), frames.front().NumberOfCells()); // it coarsens

  vtkNew<vtkFoamSource> jumping;
  Configure(jumping);
  std::string why;
  for (double t : { 7.0, 3.0, 12.0, 0.0, 5.2, 12.0, 1.0, 11.0 })
  {
    const foam::Mesh m = Frame(jumping, t);
    const int k = static_cast<int>(std::round(t));
    EXPECT_TRUE(foam::SameNetwork(m, frames[k], &why)) << "time " << t << ": " << why;
    EXPECT_EQ(jumping->GetOutput(0)->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()), k);
  }
  EXPECT_EQ(jumping->GetStepsComputed(), 12); // going back is served from the kept frames
  EXPECT_EQ(jumping->GetNumberOfCachedFrames(), 13);

  // A parameter change discards the frames.
  jumping->SetKappa(30.0);
  const foam::Mesh other = Frame(jumping, 3.0);
  EXPECT_EQ(jumping->GetStepsComputed(), 3);
  EXPECT_FALSE(foam::SameNetwork(other, frames[3]));
}

TEST(vtkFoamSource, ACacheLimitStillGivesTheSameFrames)
{
  vtkNew<vtkFoamSource> straight;
  Configure(straight);
  const foam::Mesh last = Frame(straight, 12.0);
  const foam::Mesh six = Frame(straight, 6.0);
  vtkNew<vtkFoamSource> small;
  Configure(small);
  small->SetMaximumCachedFrames(4);
  Frame(small, 12.0);
  EXPECT_LE(small->GetNumberOfCachedFrames(), 8);
  std::string why;
  EXPECT_TRUE(foam::SameNetwork(Frame(small, 6.0), six, &why)) << why;
  EXPECT_TRUE(foam::SameNetwork(Frame(small, 12.0), last, &why)) << why;
}

TEST(vtkFoamSource, OutputArraysAndTheFilmsPort)
{
  vtkNew<vtkFoamSource> s;
  Configure(s);
  const foam::Mesh m = Frame(s, 4.0);
  vtkPolyData* foamOut = s->GetOutput(0);
  vtkPolyData* films = s->GetOutput(1);
  for (const char* name : { "BubbleId", "Sides", "Area", "TargetArea", "Pressure", "Perimeter", "Boundary" })
  {
    EXPECT_NE(foamOut->GetCellData()->GetArray(name), nullptr) << name;
  }
  for (const char* name : { "FoamTime", "FoamStep", "FoamGamma", "FoamKappa", "FoamDt", "FoamTDist",
         "FoamTArea", "FoamStepT1", "FoamStepT2", "FoamTotalT1", "FoamTotalT2", "FoamRelaxConverged",
         "FoamRelaxMaxAreaError", "FoamRelaxEnergy" })
  {
    EXPECT_NE(foamOut->GetFieldData()->GetAbstractArray(name), nullptr) << name;
  }
  EXPECT_EQ(Field(foamOut, "FoamRelaxConverged"), 1.0);
  // Boundary: the cells on the ghost.
  vtkDataArray* boundary = foamOut->GetCellData()->GetArray("Boundary");
  int onGhost = 0, flagged = 0;
  for (foam::Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    for (foam::Index h : m.FaceHalfEdges(f))
    {
      if (m.IsGhost(m.Face(foam::Mesh::Twin(h))))
      {
        ++onGhost;
        break;
      }
    }
  }
  for (vtkIdType c = 0; c < boundary->GetNumberOfTuples(); ++c)
  {
    flagged += boundary->GetTuple1(c) == 1.0;
  }
  EXPECT_EQ(flagged, onGhost);
  EXPECT_GT(onGhost, 0);
  // The films: one polyline each; Laplace at equilibrium: Curvature = (p_left - p_right) / (2 gamma);
  // 2 gamma * total Length is the energy.
  ASSERT_EQ(films->GetNumberOfLines(), m.NumberOfFilms());
  vtkDataArray* k = films->GetCellData()->GetArray("Curvature");
  vtkDataArray* length = films->GetCellData()->GetArray("Length");
  auto* ids = vtkTypeInt64Array::SafeDownCast(films->GetCellData()->GetArray("BubbleIds"));
  ASSERT_TRUE(k && length && ids);
  std::map<std::int64_t, double> pressure;
  for (const foam::Cell& c : m.cells)
  {
    pressure[c.id] = c.pressure;
  }
  double total = 0.0;
  const double gamma = s->GetGamma();
  for (vtkIdType e = 0; e < films->GetNumberOfLines(); ++e)
  {
    const double laplace = (pressure[ids->GetTypedComponent(e, 0)] - pressure[ids->GetTypedComponent(e, 1)]) / (2 * gamma);
    EXPECT_NEAR(k->GetTuple1(e), laplace, 1e-6) << "film " << e;
    total += length->GetTuple1(e);
  }
  EXPECT_NEAR(2 * gamma * total / Field(foamOut, "FoamRelaxEnergy"), 1.0, 1e-12);
  EXPECT_EQ(Field(films, "FoamStep"), 4.0);
}

TEST(vtkFoamSource, BadParametersAreErrors)
{
  for (int c = 0; c < 4; ++c)
  {
    vtkNew<vtkFoamSource> s;
    Configure(s);
    switch (c)
    {
      case 0:
        s->SetGamma(-1.0);
        break;
      case 1:
        s->SetT1Distance(0.0);
        break;
      case 2:
        s->SetFileName("/nonexistent.vtp");
        break;
      default:
        s->SetBoundary(vtkFoamSource::PERIODIC);
        s->SetGhostPressure(2.0);
    }
    ErrorCounter errors(s);
    s->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors.command);
    s->UpdateTimeStep(1.0);
    EXPECT_GT(errors.errors, 0) << "case " << c;
    EXPECT_EQ(s->GetOutput(0)->GetNumberOfCells(), 0) << "case " << c;
  }
}

TEST(vtkFoamSource, APipelineWrittenAsATimeSeries)
{
  const std::string dir = testing::TempDir() + "foamsource-" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  vtkNew<vtkFoamSource> s;
  Configure(s);
  std::string err;
  ASSERT_TRUE(foam::WriteTimeSeries(s, 0, dir, "run", 3, &err, 1)) << err;
  std::vector<foam::TimeSeriesWriter::Frame> frames;
  ASSERT_TRUE(foam::TimeSeriesWriter::ReadIndex(dir + "/run.pvd", frames, &err)) << err;
  std::vector<int> steps;
  for (const auto& f : frames)
  {
    steps.push_back(f.step);
    // The films port's output of the same time, beside each frame.
    foam::Mesh m;
    ASSERT_TRUE(foam::ReadNetworkFile(dir + "/" + f.file, m, &err)) << err;
    EXPECT_EQ(f.films, "run_films_" + f.file.substr(4));
    vtkSmartPointer<vtkPolyData> films = foam::ReadPolyDataFile(dir + "/" + f.films, &err);
    EXPECT_TRUE(films && foam::CheckFilmsPolyData(films, m, &err)) << f.films << ": " << err;
  }
  EXPECT_EQ(steps, (std::vector<int>{ 0, 3, 6, 9, 12 }));
  foam::Mesh fromFile;
  ASSERT_TRUE(foam::ReadNetworkFile(dir + "/run_000009.vtp", fromFile, &err)) << err;
  std::string why;
  EXPECT_TRUE(foam::SameNetwork(fromFile, Frame(s, 9.0), &why)) << why;
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
}

TEST(vtkFoamSource, ARunThatEndsGivesItsLastFrame)
{
  vtkNew<vtkFoamSource> s;
  s->SetNumberOfCells(12);
  s->SetSeed(3);
  s->SetLloydIterations(2);
  s->SetNumberOfSteps(5000);
  const foam::Mesh m = Frame(s, 5000.0);
  EXPECT_EQ(m.NumberOfCells(), 2);
  const double step = Field(s->GetOutput(0), "FoamStep");
  EXPECT_LT(step, 5000.0);
  EXPECT_EQ(s->GetLastComputedStep(), step);
}

TEST(vtkFoamSource, ATorusRunEndsAtItsLastEquilibrium)
{
  // Data/Coarsening/torus-five-cells.vtp: step 1300 of a 300-cell periodic run (seed 1, the
  // default options). Two of its five cells meet at a film that shrinks to nothing; its T1 would
  // leave the same cell on both sides (wrapping around the torus), which no network of the model
  // holds, so no equilibrium follows: the run must end at the last equilibrium, not fail.
  const std::string path = std::string(FOAMVTK_DATA_DIR) + "/Coarsening/torus-five-cells.vtp";
  foam::Mesh m;
  std::string error;
  ASSERT_TRUE(foam::ReadNetworkFile(path, m, &error)) << error;
  foam::CoarseningOptions o;
  ASSERT_TRUE(foam::PrepareStart(m, o).converged);
  int steps = 0;
  foam::Mesh last = m;
  foam::StepReport r;
  for (; steps < 500; ++steps)
  {
    last = m;
    r = foam::CoarseningStep(m, o);
    if (!r.equilibrium.converged)
    {
      break;
    }
  }
  ASSERT_LT(steps, 500) << "the run did not reach the blocked state";
  EXPECT_NE(r.blocked.find("on both sides of the new film"), std::string::npos) << r.blocked;
  EXPECT_NE(r.blocked.find("torus"), std::string::npos) << r.blocked;
  EXPECT_TRUE(foam::Validate(m).Ok());
  EXPECT_TRUE(foam::Measure(last, o.newton).converged);
  // The source stops there: any later time gives that last equilibrium.
  vtkNew<vtkFoamSource> s;
  s->SetFileName(path.c_str());
  s->SetBoundary(vtkFoamSource::PERIODIC);
  s->SetNumberOfSteps(1000);
  ErrorCounter errors(s);
  const foam::Mesh end = Frame(s, 1000.0);
  EXPECT_EQ(errors.errors, 0);
  EXPECT_EQ(Field(s->GetOutput(0), "FoamRelaxConverged"), 1.0);
  EXPECT_EQ(Field(s->GetOutput(0), "FoamStep"), double(steps));
  EXPECT_EQ(end.NumberOfCells(), last.NumberOfCells());
  std::string why;
  EXPECT_TRUE(foam::SameNetwork(end, last, &why)) << why;
}
