// The foam program under an MPI launcher (see FoamMpi.h).
#include "FoamMpi.h"

#ifdef FOAMVTK_HAVE_MPI
#include <mpi.h>
#endif

#include <cstdlib>

namespace foam
{
namespace app
{
namespace mpi
{
namespace
{
int rank = 0;
int size = 1;
int localSize = 1;
#ifdef FOAMVTK_HAVE_MPI
bool started = false;

bool Launched()
{
  for (const char* v : { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK" })
  {
    if (std::getenv(v) != nullptr)
    {
      return true;
    }
  }
  return false;
}
#endif
} // namespace

bool Built()
{
#ifdef FOAMVTK_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void Start(int* argc, char*** argv)
{
#ifdef FOAMVTK_HAVE_MPI
  if (started || !Launched())
  {
    return;
  }
  int already = 0;
  MPI_Initialized(&already);
  if (!already)
  {
    MPI_Init(argc, argv);
  }
  started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &localSize);
  MPI_Comm_free(&local);
#else
  (void)argc;
  (void)argv;
#endif
}

void Stop()
{
#ifdef FOAMVTK_HAVE_MPI
  if (started)
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized)
    {
      MPI_Finalize();
    }
    started = false;
  }
#endif
}

int Rank()
{
  return rank;
}

int Size()
{
  return size;
}

int LocalSize()
{
  return localSize;
}

void Barrier()
{
#ifdef FOAMVTK_HAVE_MPI
  if (started)
  {
    MPI_Barrier(MPI_COMM_WORLD);
  }
#endif
}

bool AllTrue(bool ok)
{
#ifdef FOAMVTK_HAVE_MPI
  if (started && size > 1)
  {
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return all != 0;
  }
#endif
  return ok;
}

std::vector<long long> AllGather(const std::vector<long long>& mine)
{
#ifdef FOAMVTK_HAVE_MPI
  if (started && size > 1)
  {
    int n = static_cast<int>(mine.size());
    std::vector<int> counts(size), offsets(size, 0);
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int total = 0;
    for (int r = 0; r < size; ++r)
    {
      offsets[r] = total;
      total += counts[r];
    }
    std::vector<long long> all(total);
    MPI_Allgatherv(mine.data(), n, MPI_LONG_LONG, all.data(), counts.data(), offsets.data(),
      MPI_LONG_LONG, MPI_COMM_WORLD);
    return all;
  }
#endif
  return mine;
}

} // namespace mpi
} // namespace app
} // namespace foam
