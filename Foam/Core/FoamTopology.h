/**
 * @file FoamTopology.h
 * @brief Topological processes on the foam network: the T1 flip.
 *
 * T1 (FOAM-PHYSICS.md): a film whose junctions come closer than T_dist flips. With h the film's
 * half-edge from junction a to b, P = face(h) and Q = face(twin h) the cells on its two sides, R
 * the third cell at a and S the third cell at b: afterwards P and Q have lost a side and are no
 * longer neighbours, R and S have gained one and share the new film. The new film lies across the
 * old one's midpoint, perpendicular to it, with the given length; junction a moves to P's side and
 * keeps P's films, b to Q's side. Both films' lattice offsets (periodic) are recomputed, so flips
 * across the rectangle's edge work the same way. The new film is straight.
 */
#ifndef FoamTopology_h
#define FoamTopology_h

#include "FoamMesh.h"

#include <string>

namespace foam
{

/** Why a T1 was not made. */
enum class T1Refusal
{
  Done, ///< the flip was made
  CellWouldHaveOneSide, ///< P or Q has two sides (it would be left with one)
  SameCellAtBothEnds,   ///< R == S: the new film would have the same cell (e.g. the ghost) on both sides
  BadLength             ///< the new length is not positive and finite
};

const char* T1RefusalName(T1Refusal r);

/** What T1 would do with the film, without doing it. */
T1Refusal CheckT1(const Mesh& mesh, Index film);

/**
 * Flips the film (see above) when CheckT1 allows it, leaving a valid network; otherwise changes
 * nothing and returns the reason.
 */
T1Refusal T1Flip(Mesh& mesh, Index film, double newLength);

} // namespace foam

#endif
