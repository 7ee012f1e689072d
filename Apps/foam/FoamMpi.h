/**
 * @file FoamMpi.h
 * @brief The foam program under an MPI launcher (mpirun, srun): which rank this is, how many
 * there are, and the few collective steps an ensemble needs. Built without MPI (or started
 * without a launcher) it is one rank of one.
 *
 * MPI is initialized only when a launcher started the process (Open MPI's OMPI_COMM_WORLD_SIZE,
 * PMI_SIZE or PMIX_RANK in the environment): a plain `foam ...` never pays for MPI_Init.
 */
#ifndef FoamMpi_h
#define FoamMpi_h

#include <string>
#include <vector>

namespace foam
{
namespace app
{
namespace mpi
{

/** Initializes MPI when the process was started by an MPI launcher (once; safe to call again). */
void Start(int* argc, char*** argv);
/** Finalizes MPI if Start initialized it. */
void Stop();
/** Whether this program was built with MPI. */
bool Built();
/** This process's rank (0 without MPI). */
int Rank();
/** The number of ranks (1 without MPI). */
int Size();
/** Ranks of this job on this machine (1 without MPI). */
int LocalSize();
/** Waits for every rank. */
void Barrier();
/** Whether `ok` is true on every rank (a collective step: every rank must call it). */
bool AllTrue(bool ok);
/** Every rank's values (each rank gives `mine`, of any length), concatenated in rank order, on
 *  every rank. */
std::vector<long long> AllGather(const std::vector<long long>& mine);

} // namespace mpi
} // namespace app
} // namespace foam

#endif
