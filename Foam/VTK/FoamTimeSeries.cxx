#include "FoamTimeSeries.h"

#include "FoamNetworkFile.h"
#include "FoamText.h"

#include <vtkAlgorithm.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace foam
{

namespace
{
bool Exists(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

/** The value of attribute `name` in an XML start tag, or empty. */
std::string Attribute(const std::string& tag, const std::string& name)
{
  const std::string key = name + "=\"";
  const auto at = tag.find(key);
  if (at == std::string::npos)
  {
    return std::string();
  }
  const auto start = at + key.size();
  const auto end = tag.find('"', start);
  return end == std::string::npos ? std::string() : tag.substr(start, end - start);
}

bool IsRegularFile(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/** True for NAME_dddddd.vtp, the frames this writer makes (NAME_films_dddddd.vtp: their films). */
bool IsFrameName(const std::string& file, const std::string& name)
{
  const std::string prefix = name + "_";
  if (file.size() != prefix.size() + 10 || file.compare(0, prefix.size(), prefix) != 0 ||
    file.compare(file.size() - 4, 4, ".vtp") != 0)
  {
    return false;
  }
  return std::all_of(file.begin() + static_cast<long>(prefix.size()), file.end() - 4,
    [](char c) { return c >= '0' && c <= '9'; });
}

/**
 * Removes the temporary files that writes of this series left when their process was killed
 * (NAME.pvd.tmp-PID-N, NAME_dddddd.vtp.tmp-PID-N: FoamNetworkFile's names) whose process is
 * gone.
 */
void RemoveStaleTemporaryFiles(const std::string& folder, const std::string& name)
{
  DIR* d = ::opendir(folder.c_str());
  if (!d)
  {
    return;
  }
  while (const dirent* e = ::readdir(d))
  {
    const std::string file = e->d_name;
    const auto tmp = file.find(".tmp-");
    if (tmp == std::string::npos || file.compare(0, name.size(), name) != 0)
    {
      continue;
    }
    const std::string base = file.substr(0, tmp);
    if (base != name + ".pvd" && !IsFrameName(base, name) && !IsFrameName(base, name + "_films"))
    {
      continue;
    }
    const long pid = std::strtol(file.c_str() + tmp + 5, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
    {
      std::remove((folder + "/" + file).c_str());
    }
  }
  ::closedir(d);
}
/**
 * Removes the frames and films of the series `name` in the folder that `keep` does not list: what
 * a run killed between writing a frame (or its films) and the index left, or an old series.
 */
void RemoveUnlistedFrames(
  const std::string& folder, const std::string& name, const std::vector<TimeSeriesWriter::Frame>& keep)
{
  std::set<std::string> listed;
  for (const auto& f : keep)
  {
    listed.insert(f.file);
    listed.insert(f.films);
  }
  DIR* d = ::opendir(folder.c_str());
  if (!d)
  {
    return;
  }
  std::vector<std::string> remove;
  while (const dirent* e = ::readdir(d))
  {
    const std::string file = e->d_name;
    if ((IsFrameName(file, name) || IsFrameName(file, name + "_films")) && !listed.count(file))
    {
      remove.push_back(folder + "/" + file);
    }
  }
  ::closedir(d);
  for (const std::string& path : remove)
  {
    std::remove(path.c_str());
  }
}
} // namespace

std::string TimeSeriesWriter::FolderOf(const std::string& path)
{
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, std::max<std::size_t>(slash, 1));
}

bool TimeSeriesWriter::ReadIndex(const std::string& pvd, std::vector<Frame>& frames, std::string* error)
{
  std::ifstream in(pvd);
  if (!in)
  {
    return Fail(error, Cat("cannot read ", pvd));
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  if (s.find("<VTKFile") == std::string::npos || s.find("type=\"Collection\"") == std::string::npos)
  {
    return Fail(error, Cat(pvd, " is not a ParaView collection (.pvd) file"));
  }
  frames.clear();
  std::string lastTimestep;
  for (auto at = s.find("<DataSet"); at != std::string::npos; at = s.find("<DataSet", at + 1))
  {
    const auto end = s.find('>', at);
    if (end == std::string::npos)
    {
      return Fail(error, Cat(pvd, ": a DataSet entry is cut off"));
    }
    const std::string tag = s.substr(at, end - at);
    Frame f;
    f.file = Attribute(tag, "file");
    const std::string t = Attribute(tag, "timestep");
    const std::string part = Attribute(tag, "part");
    if (f.file.empty() || t.empty())
    {
      return Fail(error, Cat(pvd, ": a DataSet entry has no file or timestep"));
    }
    if (!part.empty() && part != "0")
    {
      // Part 1: the films of the frame of the same time step (listed after it); others: ignored.
      if (part == "1" && !frames.empty() && Attribute(tag, "timestep") == lastTimestep)
      {
        frames.back().films = f.file;
      }
      continue;
    }
    // The step is the number in the file name (NAME_000123.vtp), else the entry's position.
    std::string step;
    const auto us = f.file.rfind('_'), dot = f.file.rfind(".vtp");
    if (us != std::string::npos && dot != std::string::npos && dot > us + 1)
    {
      step = f.file.substr(us + 1, dot - us - 1);
      if (step.find_first_not_of("0123456789") != std::string::npos)
      {
        step.clear();
      }
    }
    try
    {
      f.time = std::stod(t);
      f.step = step.empty() ? static_cast<int>(frames.size()) : std::stoi(step);
    }
    catch (const std::exception&)
    {
      return Fail(error, Cat(pvd, ": a DataSet entry has a bad timestep '", t, "'"));
    }
    frames.push_back(f);
    lastTimestep = t;
  }
  return true;
}

bool TimeSeriesWriter::Open(
  const std::string& folder, const std::string& name, bool resume, std::string* error)
{
  if (name.empty() || name.find('/') != std::string::npos)
  {
    return Fail(error, Cat("the series name '", name, "' must be a plain file name"));
  }
  this->Folder = folder.empty() ? "." : folder;
  this->Name = name;
  this->List.clear();
  if (!MakeFolders(this->Folder, error))
  {
    return false;
  }
  if (::access(this->Folder.c_str(), W_OK) != 0)
  {
    return Fail(error, Cat("the folder ", this->Folder, " is not writable"));
  }
  const std::string pvd = this->IndexPath();
  // Removing old frames and rewriting the index are one unit for the interrupt handlers: a kill
  // between them would leave an index that lists removed files.
  const WriteUnit unit;
  RemoveStaleTemporaryFiles(this->Folder, this->Name);
  std::vector<Frame> old;
  if (Exists(pvd) && !ReadIndex(pvd, old, error))
  {
    return false;
  }
  if (resume)
  {
    if (old.empty())
    {
      return Fail(error, Cat("there is no series to resume in ", pvd));
    }
    // Only an index this writer could have written: its own frame names, steps increasing.
    for (std::size_t i = 0; i < old.size(); ++i)
    {
      const Frame& f = old[i];
      if (!IsFrameName(f.file, this->Name))
      {
        return Fail(error, Cat(pvd, ": entry ", i + 1, " ('", f.file, "') is not a frame of the series '",
          this->Name, "' (", this->Name, "_NNNNNN.vtp); cannot resume"));
      }
      if (i > 0 && f.step <= old[i - 1].step)
      {
        return Fail(error, Cat(pvd, ": entry ", i + 1, " (step ", f.step,
          ") does not follow step ", old[i - 1].step, "; cannot resume"));
      }
      if (IsRegularFile(this->Folder + "/" + f.file))
      {
        this->List.push_back(f);
        if (!f.films.empty() && !IsRegularFile(this->FilmsPath(f)))
        {
          this->List.back().films.clear();
        }
      }
    }
    if (this->List.empty())
    {
      return Fail(error, Cat(pvd, " lists no frame that is on disk; cannot resume"));
    }
    RemoveUnlistedFrames(this->Folder, this->Name, this->List);
    return this->WriteIndex(error);
  }
  for (const Frame& f : old)
  {
    std::remove((this->Folder + "/" + f.file).c_str());
    if (!f.films.empty())
    {
      std::remove((this->Folder + "/" + f.films).c_str());
    }
  }
  RemoveUnlistedFrames(this->Folder, this->Name, {});
  return this->WriteIndex(error);
}

bool TimeSeriesWriter::WriteFrame(
  vtkPolyData* data, int step, double time, std::string* error, vtkPolyData* films)
{
  std::ostringstream number;
  number << std::setw(6) << std::setfill('0') << step << ".vtp";
  Frame f{ step, time, this->Name + "_" + number.str(), std::string() };
  // The frame, its films and the index that lists them are one unit for the interrupt handlers:
  // a signal waits for the frame, which is then complete and listed (a kill between the index's
  // rename and the end of the files' being unlisted, measured before: 3 of 60 runs killed at
  // random listed a frame whose files the handler had removed). The unlisted files below are
  // for a handler that gives up waiting.
  const WriteUnit unit;
  // Files of a new step are unlisted until the index is written: an interrupt removes them. (A
  // step written again keeps its files: the old index still lists them.)
  const bool fresh = std::none_of(
    this->List.begin(), this->List.end(), [&](const Frame& g) { return g.step == step; });
  ClearUnlistedFiles();
  if (films)
  {
    f.films = this->Name + "_films_" + number.str();
    if (!WritePolyDataFile(films, this->FilmsPath(f), error))
    {
      return false;
    }
    if (fresh)
    {
      AddUnlistedFile(this->FilmsPath(f));
    }
  }
  if (!WritePolyDataFile(data, this->Folder + "/" + f.file, error))
  {
    if (fresh && films)
    {
      std::remove(this->FilmsPath(f).c_str());
    }
    ClearUnlistedFiles();
    return false;
  }
  if (fresh)
  {
    AddUnlistedFile(this->Folder + "/" + f.file);
  }
  while (!this->List.empty() && this->List.back().step >= step)
  {
    this->List.pop_back();
  }
  this->List.push_back(f);
  const bool listed = this->WriteIndex(error);
  ClearUnlistedFiles();
  return listed;
}

bool TimeSeriesWriter::TruncateAfter(int step, std::string* error)
{
  const WriteUnit unit; // the removals and the index that no longer lists them, as in Open
  while (!this->List.empty() && this->List.back().step > step)
  {
    std::remove(this->Path(this->List.back()).c_str());
    if (!this->List.back().films.empty())
    {
      std::remove(this->FilmsPath(this->List.back()).c_str());
    }
    this->List.pop_back();
  }
  return this->WriteIndex(error);
}

bool TimeSeriesWriter::WriteIndex(std::string* error)
{
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "  <Collection>\n";
  s << std::setprecision(17);
  for (const Frame& f : this->List)
  {
    s << "    <DataSet timestep=\"" << f.time << "\" group=\"\" part=\"0\" name=\"Bubbles\" file=\""
      << f.file << "\"/>\n";
    if (!f.films.empty())
    {
      s << "    <DataSet timestep=\"" << f.time << "\" group=\"\" part=\"1\" name=\"Films\" file=\""
        << f.films << "\"/>\n";
    }
  }
  s << "  </Collection>\n</VTKFile>\n";
  return WriteTextFile(this->IndexPath(), s.str(), error);
}

bool WriteTimeSeries(vtkAlgorithm* algorithm, int port, const std::string& folder,
  const std::string& name, int every, std::string* error, int filmsPort)
{
  if (!algorithm || port < 0 || port >= algorithm->GetNumberOfOutputPorts() || every < 1 ||
    filmsPort >= algorithm->GetNumberOfOutputPorts() || filmsPort == port)
  {
    return Fail(error, "WriteTimeSeries: no algorithm, no such output port, or every < 1");
  }
  algorithm->UpdateInformation();
  vtkInformation* info = algorithm->GetOutputInformation(port);
  std::vector<double> times;
  if (info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const double* t = info->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    times.assign(t, t + info->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  if (times.empty())
  {
    times.push_back(0.0); // not temporal: one frame
  }
  TimeSeriesWriter writer;
  if (!writer.Open(folder, name, false, error))
  {
    return false;
  }
  int previous = -1;
  for (std::size_t i = 0; i < times.size(); ++i)
  {
    if (i % static_cast<std::size_t>(every) != 0 && i + 1 != times.size())
    {
      continue;
    }
    if (!algorithm->UpdateTimeStep(times[i]))
    {
      return Fail(error, Cat("the pipeline failed at time ", times[i]));
    }
    vtkPolyData* out = vtkPolyData::SafeDownCast(algorithm->GetOutputDataObject(port));
    if (!out)
    {
      return Fail(error, "the pipeline's output is not a vtkPolyData");
    }
    vtkDataArray* s = out->GetFieldData()->GetArray("FoamStep");
    const int step = s && s->GetNumberOfTuples() == 1 ? static_cast<int>(s->GetTuple1(0))
                                                      : static_cast<int>(i);
    if (step <= previous)
    {
      break; // the run ended before this time
    }
    const double time = out->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP())
      ? out->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP())
      : times[i];
    vtkPolyData* films =
      filmsPort >= 0 ? vtkPolyData::SafeDownCast(algorithm->GetOutputDataObject(filmsPort)) : nullptr;
    if (filmsPort >= 0 && !films)
    {
      return Fail(error, "the pipeline's films output is not a vtkPolyData");
    }
    if (!writer.WriteFrame(out, step, time, error, films))
    {
      return false;
    }
    previous = step;
  }
  return true;
}

} // namespace foam
