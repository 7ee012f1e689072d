/**
 * @file FoamTimeSeries.h
 * @brief A time series on disk: NAME_000123.vtp frames and a NAME.pvd index for ParaView.
 *
 * Every frame is written under a temporary name and renamed when complete; the .pvd is rewritten
 * the same way after each frame, so that at every moment it lists exactly the complete frames on
 * disk, also when a run is killed half-way. A series can be reopened to continue (resume) from its
 * last frame.
 */
#ifndef FoamTimeSeries_h
#define FoamTimeSeries_h

#include <string>
#include <vector>

class vtkAlgorithm;
class vtkPolyData;

namespace foam
{

class TimeSeriesWriter
{
public:
  struct Frame
  {
    int step = 0;
    double time = 0.0;
    std::string file; ///< relative to the folder
  };

  /**
   * Opens NAME.pvd in folder (created if missing). resume = false: a new series (frames of an old
   * series of that name are removed). resume = true: the frames the old index lists and that are
   * on disk are kept (an error if there is no such series).
   */
  bool Open(const std::string& folder, const std::string& name, bool resume, std::string* error);

  /** Writes the frame file and then the index. */
  bool WriteFrame(vtkPolyData* data, int step, double time, std::string* error);

  /** Keeps only the frames up to and including `step` (their files stay; later ones go). */
  bool TruncateAfter(int step, std::string* error);

  const std::vector<Frame>& Frames() const { return this->List; }
  std::string Path(const Frame& f) const { return this->Folder + "/" + f.file; }
  std::string IndexPath() const { return this->Folder + "/" + this->Name + ".pvd"; }

  /** The folder of a file path (where a .pvd's frame names are relative to); "." if none. */
  static std::string FolderOf(const std::string& path);

  /** The frames an existing .pvd lists (in its order), or false with a reason. */
  static bool ReadIndex(const std::string& pvd, std::vector<Frame>& frames, std::string* error);

private:
  bool WriteIndex(std::string* error);
  std::string Folder;
  std::string Name;
  std::vector<Frame> List;
};

/**
 * Runs a pipeline over time and writes it as a series: for every `every`-th time of the
 * TIME_STEPS that the algorithm's output port announces (and the last), UpdateTimeStep, then the
 * output (which must be a vtkPolyData) is written as a frame. The frame's step is its FoamStep
 * field data when present (vtkFoamSource), else the index of the time; its time is the output's
 * DATA_TIME_STEP, else the requested time. Frames whose step repeats the previous one (a run that
 * ended early) end the series. Returns false with a reason; the frames written stay valid.
 */
bool WriteTimeSeries(vtkAlgorithm* algorithm, int port, const std::string& folder,
  const std::string& name, int every, std::string* error);

} // namespace foam

#endif
