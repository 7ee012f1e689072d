#include "FoamNetworkFile.h"

#include "FoamMemory.h"
#include "FoamText.h"
#include "FoamXMLCheck.h"

#include <vtkCommand.h>
#include <vtkSmartPointer.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <pthread.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

namespace foam
{

namespace
{
/** Keeps the first line of a VTK message: its text without the "ERROR: In file, line" part. */
std::string CleanMessage(std::string s)
{
  const auto colon = s.rfind("): ");
  if (colon != std::string::npos)
  {
    s = s.substr(colon + 3);
  }
  for (char& c : s)
  {
    if (c == '\n' || c == '\r')
    {
      c = ' ';
    }
  }
  while (!s.empty() && s.back() == ' ')
  {
    s.pop_back();
  }
  return s;
}

/**
 * Keeps the error messages of the VTK objects it observes (ErrorEvent) and swallows their
 * warnings, so that they are neither printed nor shown: the reason of a refusal is our own one
 * line. It observes the objects only, never the process's output window (which is ParaView's in
 * the plugin, and other threads may be writing to).
 */
class MessageObserver : public vtkCommand
{
public:
  static MessageObserver* New() { return new MessageObserver; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::ErrorEvent)
    {
      ++this->Errors;
      if (this->First.empty() && data)
      {
        this->First = CleanMessage(static_cast<const char*>(data));
      }
    }
  }
  /** Observes the errors and warnings of o. */
  void Watch(vtkObject* o)
  {
    o->AddObserver(vtkCommand::ErrorEvent, this);
    o->AddObserver(vtkCommand::WarningEvent, this);
  }
  std::string First;
  int Errors = 0;
};

// The temporary file being written, for the signal handler (async-signal-safe access only).
char PendingTemporary[4096] = { 0 };
volatile std::sig_atomic_t HavePending = 0;

void SetPending(const std::string& path)
{
  HavePending = 0;
  const std::size_t n = std::min(path.size(), sizeof(PendingTemporary) - 1);
  std::memcpy(PendingTemporary, path.data(), n);
  PendingTemporary[n] = 0;
  HavePending = 1;
}

void ClearPending()
{
  HavePending = 0;
}

char Unlisted[2][4096] = { { 0 }, { 0 } };
volatile std::sig_atomic_t UnlistedCount = 0;

// Write units in progress (WriteUnit), and whether a handler has begun: lock-free atomics, safe
// in a signal handler; sequentially consistent, so that a unit that starts and a handler that
// begins cannot both miss each other.
std::atomic<int> WriteUnits{ 0 };
std::atomic<int> Interrupted{ 0 };
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs lock-free atomics");

extern "C" void RemovePendingAndExit(int sig)
{
  Interrupted.store(1);
  // A unit of writes in progress ends first (e.g. a frame and the index that lists it): its
  // thread has the signals blocked, so this is another thread.
  for (int waited = 0; WriteUnits.load() > 0 && waited < 60000; ++waited)
  {
    const timespec ms{ 0, 1000000 };
    ::nanosleep(&ms, nullptr);
  }
  if (HavePending)
  {
    ::unlink(PendingTemporary);
  }
  for (int k = 0; k < UnlistedCount && k < 2; ++k)
  {
    ::unlink(Unlisted[k]);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string TemporaryName(const std::string& path)
{
  std::random_device rd;
  return Cat(path, ".tmp-", ::getpid(), "-", rd() % 1000000);
}
} // namespace

void AddUnlistedFile(const std::string& path)
{
  const int k = UnlistedCount;
  if (k >= 2)
  {
    return;
  }
  const std::size_t n = std::min(path.size(), sizeof(Unlisted[k]) - 1);
  std::memcpy(Unlisted[k], path.data(), n);
  Unlisted[k][n] = 0;
  UnlistedCount = k + 1;
}

void ClearUnlistedFiles()
{
  UnlistedCount = 0;
}

namespace
{
thread_local int UnitDepth = 0; // this thread's nested WriteUnits
}

WriteUnit::WriteUnit()
{
  sigset_t block;
  sigemptyset(&block);
  for (int sig : { SIGINT, SIGTERM, SIGHUP })
  {
    sigaddset(&block, sig);
  }
  pthread_sigmask(SIG_BLOCK, &block, &this->Saved);
  WriteUnits.fetch_add(1);
  if (UnitDepth++ == 0 && Interrupted.load())
  {
    // A handler is removing the files and ending the program: nothing more is written.
    WriteUnits.fetch_sub(1);
    for (;;)
    {
      ::pause();
    }
  }
}

WriteUnit::~WriteUnit()
{
  --UnitDepth;
  WriteUnits.fetch_sub(1);
  pthread_sigmask(SIG_SETMASK, &this->Saved, nullptr);
}

void RemoveTemporaryFilesOnInterrupt()
{
  for (int sig : { SIGINT, SIGTERM, SIGHUP })
  {
    std::signal(sig, RemovePendingAndExit);
  }
}

bool MakeFolders(const std::string& path, std::string* error)
{
  std::error_code ec;
  std::filesystem::create_directories(path.empty() ? std::string(".") : path, ec);
  if (ec || !std::filesystem::is_directory(path.empty() ? std::string(".") : path))
  {
    return Fail(error, Cat("cannot create the folder ", path, ec ? ": " + ec.message() : std::string()));
  }
  return true;
}

bool WritePolyDataFile(vtkPolyData* data, const std::string& path, std::string* error)
{
  if (path.empty())
  {
    return Fail(error, "no output file name");
  }
  const auto slash = path.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, std::max<std::size_t>(slash, 1));
  if (::access(folder.c_str(), W_OK) != 0)
  {
    return Fail(error, Cat("cannot write ", path, ": the folder ", folder,
      " does not exist or is not writable"));
  }
  const std::string tmp = TemporaryName(path);
  // Removes the temporary file on every way out (an error, an exception) unless it was renamed.
  struct TemporaryGuard
  {
    const std::string& Path;
    bool Keep = false;
    ~TemporaryGuard()
    {
      if (!this->Keep)
      {
        std::remove(this->Path.c_str());
      }
      ClearPending();
    }
  } guard{ tmp };
  SetPending(tmp);
  vtkNew<MessageObserver> messages;
  vtkNew<vtkXMLPolyDataWriter> writer;
  messages->Watch(writer);
  writer->SetInputData(data);
  writer->SetFileName(tmp.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  // zlib's fastest level: measured on a 100,000-cell frame (read and written again by
  // `foam generate --from`), 7.97 s against 9.16 s at VTK's default level 5 (44 s at 9), for
  // files of 83.9 against 82.7 MB (the arcs' points and the cells' triangles hardly compress).
  writer->SetCompressorTypeToZLib();
  writer->SetCompressionLevel(1);
  writer->SetHeaderTypeToUInt64();
  const int ok = writer->Write();
  if (!ok || messages->Errors > 0)
  {
    return Fail(error, Cat("cannot write ", path, ": ",
      messages->First.empty() ? "the writer failed" : messages->First));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    return Fail(error, Cat("cannot write ", path, ": renaming the finished file failed"));
  }
  guard.Keep = true;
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
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
    {
      Fail(error, Cat("cannot read ", path, ": permission denied"));
      return nullptr;
    }
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad())
    {
      Fail(error, Cat("cannot read ", path, ": a read error"));
      return nullptr;
    }
  }
  return ReadPolyDataBuffer(bytes, path, error);
}

vtkSmartPointer<vtkPolyData> ReadPolyDataBuffer(
  const std::string& bytes, const std::string& name, std::string* error)
{
  // VTK's reader trusts the sizes a file declares; check them first (FoamXMLCheck.h).
  std::string why;
  if (bytes.compare(0, 5, "<?xml") != 0 && bytes.compare(0, 8, "<VTKFile") != 0)
  {
    Fail(error, Cat("cannot read ", name, ": not a VTK XML PolyData (.vtp) file"));
    return nullptr;
  }
  if (!CheckPolyDataXML(bytes.data(), bytes.size(), &why))
  {
    Fail(error, Cat("cannot read ", name, ": ", why));
    return nullptr;
  }
  vtkNew<MessageObserver> messages;
  vtkNew<vtkXMLPolyDataReader> reader;
  messages->Watch(reader);
  reader->SetReaderErrorObserver(messages);
  reader->SetParserErrorObserver(messages);
  reader->ReadFromInputStringOn();
  reader->SetInputString(bytes);
  reader->Update();
  if (messages->Errors > 0)
  {
    Fail(error, Cat("cannot read ", name, ": ", messages->First));
    return nullptr;
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(reader->GetOutput());
  if (!CheckPolyDataCells(out, &why))
  {
    Fail(error, Cat("cannot read ", name, ": ", why));
    return nullptr;
  }
  return out;
}

bool WriteFileAtomically(const std::string& path,
  const std::function<bool(const std::string& temporary)>& write, std::string* error)
{
  const std::string tmp = TemporaryName(path);
  SetPending(tmp);
  bool ok = write(tmp);
  if (ok)
  {
    ok = std::rename(tmp.c_str(), path.c_str()) == 0;
  }
  if (!ok)
  {
    std::remove(tmp.c_str());
  }
  ClearPending();
  return ok ? true : Fail(error, Cat("cannot write ", path));
}

bool WriteTextFile(const std::string& path, const std::string& text, std::string* error)
{
  const std::string tmp = TemporaryName(path);
  SetPending(tmp);
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    ok = static_cast<bool>(out);
  }
  if (ok)
  {
    ok = std::rename(tmp.c_str(), path.c_str()) == 0;
  }
  if (!ok)
  {
    std::remove(tmp.c_str());
  }
  ClearPending();
  return ok ? true : Fail(error, Cat("cannot write ", path));
}

bool WriteNetworkFile(
  const Mesh& mesh, const std::string& path, std::string* error, const PolyDataOptions& options)
{
  vtkSmartPointer<vtkPolyData> pd = MeshToPolyData(mesh, options);
  return WritePolyDataFile(pd, path, error);
}

bool ReadNetworkFile(const std::string& path, Mesh& out, std::string* error)
{
  std::string why;
  {
    vtkSmartPointer<vtkPolyData> pd = ReadPolyDataFile(path, error);
    if (!pd)
    {
      return false;
    }
    if (!PolyDataToMesh(pd, out, &why))
    {
      return Fail(error, Cat(path, ": ", why));
    }
  }
  ReturnFreeMemory(); // what the reading used (FoamMemory.h)
  return true;
}

} // namespace foam
