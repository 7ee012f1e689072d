/**
 * @file FoamTimeSeries.h
 * @brief A time series on disk: NAME_000123.vtp frames and a NAME.pvd index for ParaView.
 *
 * A frame may have its films beside it (NAME_films_000123.vtp, the polylines of FilmsPolyData):
 * the index lists the bubbles as part 0 ("Bubbles") and the films as part 1 ("Films") of the same
 * time step, so that ParaView opens both as the two blocks of one multiblock data set; readers of
 * the series (ReadIndex) take part 0 as the frame.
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
    std::string file;  ///< relative to the folder
    std::string films; ///< the films' file (part 1 of the same time step), or empty
  };

  /**
   * Opens NAME.pvd in folder (created if missing). resume = false: a new series (frames of an old
   * series of that name are removed). resume = true: the frames the old index lists and that are
   * on disk are kept (an error if there is no such series). Each of Open, WriteFrame and
   * TruncateAfter is one WriteUnit: an interrupt waits for it, so that the index on disk lists
   * exactly the complete frames.
   */
  bool Open(const std::string& folder, const std::string& name, bool resume, std::string* error);

  /** Writes the films' file (if films is given), the frame file and then the index. */
  bool WriteFrame(vtkPolyData* data, int step, double time, std::string* error,
    vtkPolyData* films = nullptr);

  /** Keeps only the frames up to and including `step` (their files stay; later ones go). */
  bool TruncateAfter(int step, std::string* error);

  const std::vector<Frame>& Frames() const { return this->List; }
  std::string Path(const Frame& f) const { return this->Folder + "/" + f.file; }
  std::string FilmsPath(const Frame& f) const { return this->Folder + "/" + f.films; }
  std::string IndexPath() const { return this->Folder + "/" + this->Name + ".pvd"; }

  /** The folder of a file path (where a .pvd's frame names are relative to); "." if none. */
  static std::string FolderOf(const std::string& path);

  /**
   * The frames an existing .pvd lists (in its order): its entries without a part or of part 0,
   * each with the file of part 1 of its time step as its films; entries of other parts are
   * ignored. False with a reason.
   */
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
 * output (which must be a vtkPolyData) is written as a frame, with output port filmsPort's
 * (when not negative: vtkFoamSource's port 1) as its films. The frame's step is its FoamStep
 * field data when present (vtkFoamSource), else the index of the time; its time is the output's
 * DATA_TIME_STEP, else the requested time. Frames whose step repeats the previous one (a run that
 * ended early) end the series. Returns false with a reason; the frames written stay valid.
 */
bool WriteTimeSeries(vtkAlgorithm* algorithm, int port, const std::string& folder,
  const std::string& name, int every, std::string* error, int filmsPort = -1);

} // namespace foam

#endif
