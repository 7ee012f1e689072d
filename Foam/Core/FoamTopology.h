/**
 * @file FoamTopology.h
 * @brief Topological processes on the foam network: T1 flips, T2 removal of three-sided cells,
 * removal of two-sided cells, and the forced collapse of a cell of any side number.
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

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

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
 * What a T1 changes: the ten half-edges of the film and of its four neighbouring films, its two
 * junctions, the cells on its sides and the bulges of the five films (a caller may change the
 * neighbours' bulges after the flip and still undo it). T1Flip fills it before it changes anything;
 * UndoT1 puts the network back exactly (a local snapshot instead of a copy of the whole mesh).
 */
struct T1Undo
{
  Index film = None;
  Index halfEdge[10] = {};
  HalfEdge savedHalfEdge[10];
  Index junction[2] = { None, None };
  Junction savedJunction[2];
  Index cell[2] = { None, None };
  Index savedCellHalfEdge[2] = { None, None };
  Index film5[5] = {}; ///< the film and its four neighbours
  double bulge[5] = {};
};

/**
 * Flips the film (see above) when CheckT1 allows it, leaving a valid network; otherwise changes
 * nothing and returns the reason. With `undo`, records what the flip changes (see T1Undo).
 */
T1Refusal T1Flip(Mesh& mesh, Index film, double newLength, T1Undo* undo = nullptr);

/** Undoes the flip that filled `undo` (nothing may have changed the network since). */
void UndoT1(Mesh& mesh, const T1Undo& undo);

/** Why a cell was not removed. */
enum class RemovalRefusal
{
  Done,              ///< the cell was removed
  NotACell,          ///< the index is out of range, or the ghost
  WrongSides,        ///< T2 needs three sides, RemoveTwoSidedCell two
  NeighbourTooSmall, ///< a neighbour would be left with fewer than two sides
  LastCells,         ///< a free cluster of two cells, or a periodic foam of three: nothing to remove into
  NoFlipPossible     ///< CollapseCell: no film of the cell can flip (T1 rules) to reduce it
};

const char* RemovalRefusalName(RemovalRefusal r);

/** What RemoveCell would do with cell f, without doing it. */
RemovalRefusal CheckRemoval(const Mesh& mesh, Index f);

/**
 * Removes cell f (T2 for three sides, the lens rule for two), leaving a valid network; otherwise
 * changes nothing and returns the reason.
 *  - Three sides (T2, FOAM-PHYSICS.md): the cell vanishes into one junction at the mean of its
 *    three junctions; its three neighbours each lose a side (the film they shared with it).
 *    Refused when a neighbour has two sides.
 *  - Two sides (a lens between neighbours N0 and N1): the lens and its two junctions vanish and
 *    the two films that met it at its tips become one straight film between N0 and N1, which each
 *    lose two sides. Refused when a neighbour has fewer than four sides.
 * The cell's target area goes in equal shares to its real neighbours (periodic foams keep their
 * total), their pressures are kept, and the removed films' bulges are gone; the remaining films
 * keep theirs, except the merged film of a lens, which is straight. Indices change: the last
 * junctions, films and cells move into the freed places (BubbleIds do not change); the ghost stays
 * the last face. Returns the BubbleIds of the neighbours in `neighbours` if given.
 */
RemovalRefusal RemoveCell(Mesh& mesh, Index f, std::vector<std::int64_t>* neighbours = nullptr);

/** What CollapseCell did. */
struct CollapseResult
{
  RemovalRefusal result = RemovalRefusal::Done;
  int t1Flips = 0; ///< flips of the cell's films that brought it down to three (or two) sides
};

/**
 * Forced collapse (the paper's Figure 7): while the cell has more than three sides, its shortest
 * film that may flip (CheckT1) flips, with a new film of length newLength; then the cell is
 * removed (RemoveCell). On refusal the flips already made stay (the network is valid after each).
 * The cell is named by its BubbleId, since the flips do not change it and removals renumber.
 */
CollapseResult CollapseCell(Mesh& mesh, std::int64_t bubbleId, double newLength);

/** The cells due to vanish, as (target area, BubbleId), smallest target first: those with at most
 *  three sides and a target of at most `t2Area`, and any with a target of at most `anySides`
 *  (default: none by target alone). The ghost is never one. BubbleIds, since removals renumber. */
std::vector<std::pair<double, std::int64_t>> SmallCells(
  const Mesh& mesh, double t2Area, double anySides = -1.0);

/** Index of the cell with the given BubbleId, or None. O(cells). */
Index FindCell(const Mesh& mesh, std::int64_t bubbleId);

/** A film named by its four cells' BubbleIds, which removals do not change: the two it separates
 *  and the third cell at each of its ends, each pair in ascending order (-1: the ghost). */
std::array<std::int64_t, 4> FilmCells(const Mesh& mesh, Index film);

/** The position of the square (x, y) of a 2^16 x 2^16 grid along a Hilbert curve. */
std::uint64_t HilbertIndex(std::uint32_t x, std::uint32_t y);

/**
 * Renumbers the real cells along a Hilbert curve over their first junctions' positions (ties in
 * their old order), then the junctions and the films in the order the cells meet them (a film
 * keeps its orientation); the ghost stays last. Geometry, topology, pressures, targets and
 * BubbleIds are unchanged: only the numbers. Neighbours then get nearby numbers, and every pass
 * over the network walks memory nearly in order. Returns the new number of every old face.
 */
std::vector<Index> RenumberAlongHilbertCurve(Mesh& mesh);

} // namespace foam

#endif
