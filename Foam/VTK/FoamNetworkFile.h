/**
 * @file FoamNetworkFile.h
 * @brief Reading and writing foam networks as .vtp files (vtkXMLPolyDataWriter/Reader).
 *
 * Writing is atomic: the file is written under a temporary name in the same folder and renamed
 * when complete, so a file that exists is always complete and valid. Reading checks the file and
 * the network it holds and refuses bad files with a one-line message naming the problem.
 */
#ifndef FoamNetworkFile_h
#define FoamNetworkFile_h

#include "FoamMesh.h"
#include "FoamPolyData.h"

#include <vtkSmartPointer.h>

#include <functional>
#include <signal.h>
#include <string>

class vtkPolyData;

namespace foam
{

/**
 * Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporary file of a write in
 * progress before the program ends by the signal, so that an interrupted run leaves neither a
 * partial file nor a stray temporary one. For programs; call once at start.
 */
void RemoveTemporaryFilesOnInterrupt();

/**
 * Files that are complete but not yet listed by the index that makes them part of a series
 * (a frame and its films, between their writes and the index's): the interrupt handlers remove
 * them too, so that an interrupted series has no unlisted files. Up to two at a time; cleared by
 * ClearUnlistedFiles once the index lists them.
 */
void AddUnlistedFile(const std::string& path);
void ClearUnlistedFiles();

/**
 * A unit of writes (TimeSeriesWriter's frame with its films and the index that lists them; its
 * removal of frames with the index that no longer lists them) that the interrupt handlers let
 * finish. While a unit is alive its thread does not take SIGINT, SIGTERM or SIGHUP; a handler that
 * runs in another thread
 * meanwhile waits for the unit to end (at most 60 s) before it removes the temporary and unlisted
 * files and ends the program, so that no file appears, and no listed file goes, after its
 * clean-up. A unit that would start once a handler has begun does not start: its thread waits
 * for the end of the program. Units nest (only the outermost one counts).
 */
class WriteUnit
{
public:
  WriteUnit();
  ~WriteUnit();
  WriteUnit(const WriteUnit&) = delete;
  WriteUnit& operator=(const WriteUnit&) = delete;

private:
  sigset_t Saved; ///< the thread's signal mask before the unit
};

/** Creates a folder and any missing parents (like mkdir -p); false with a one-line reason. */
bool MakeFolders(const std::string& path, std::string* error);

/** Writes any poly data atomically (binary, appended, zlib-compressed). */
bool WritePolyDataFile(vtkPolyData* data, const std::string& path, std::string* error);

/**
 * Runs write(temporary) for a temporary name in the same folder and renames the file to path when
 * it returns true (removes it otherwise, and on SIGINT/SIGTERM/SIGHUP with
 * RemoveTemporaryFilesOnInterrupt). For files other libraries write (a PNG from Cairo).
 */
bool WriteFileAtomically(const std::string& path,
  const std::function<bool(const std::string& temporary)>& write, std::string* error);
/** Writes a text file atomically (temporary name in the same folder, then rename). */
bool WriteTextFile(const std::string& path, const std::string& text, std::string* error);
/** Reads a .vtp file; nullptr with a one-line reason on failure. */
vtkSmartPointer<vtkPolyData> ReadPolyDataFile(const std::string& path, std::string* error);
/** Reads the bytes of a .vtp file (checked by CheckPolyDataXML before VTK parses them, and by
 *  CheckPolyDataCells after); `name` names it in messages. */
vtkSmartPointer<vtkPolyData> ReadPolyDataBuffer(
  const std::string& bytes, const std::string& name, std::string* error);

/** Writes a network (MeshToPolyData) atomically. */
bool WriteNetworkFile(const Mesh& mesh, const std::string& path, std::string* error,
  const PolyDataOptions& options = {});

/** Reads a network: exact from our own files, rebuilt from the polygons of plain ones. */
bool ReadNetworkFile(const std::string& path, Mesh& out, std::string* error);

} // namespace foam

#endif
