/**
 * @file FoamValidate.h
 * @brief Checks every invariant of a foam network and says which element broke which rule.
 */
#ifndef FoamValidate_h
#define FoamValidate_h

#include "FoamMesh.h"

#include <string>
#include <vector>

namespace foam
{

/** One broken rule: the element (e.g. "junction 12") and what is wrong with it. */
struct Problem
{
  std::string rule;    ///< short rule name: "twin", "cycle", "trivalence", ...
  std::string element; ///< "half-edge 7", "film 3", "junction 12", "cell 4 (id 9)", "network"
  std::string message; ///< what exactly is wrong
  std::string ToString() const;
};

struct ValidationReport
{
  std::vector<Problem> problems; ///< the first MaxProblems problems found
  std::size_t count = 0;         ///< how many problems were found in all
  bool Ok() const { return count == 0; }
  /** The first problem as one line (and how many more), or "valid". */
  std::string Summary() const;
};

/**
 * Checks: index ranges; twins (the twin of h starts where h ends, faces differ: no face touches
 * itself along a film; no loop films); next/prev links and closed face cycles covering every
 * half-edge once; trivalence (exactly three films at every junction, one fan); ghost rules (free:
 * one ghost, the last face, touching each junction at most once, zero offsets; periodic: no ghost,
 * positive periods, opposite twin offsets, offsets adding up to zero around every face, junctions
 * inside the rectangle, offsets of at most 4 periods; free: no period); Euler relations of
 * FOAM-PHYSICS.md; a connected network; finite positions, pressures and bulges in (-pi, pi);
 * positive finite target areas; unique ids below nextId; and geometry: films of non-zero length,
 * cells of positive area whose boundaries turn once (no loops), covering the cluster (the ghost encloses what the cells cover) or the
 * rectangle exactly once.
 */
ValidationReport Validate(const Mesh& mesh, std::size_t maxProblems = 20);

/** Validate without the geometric checks (lengths, areas, covering): the topology and data only. */
ValidationReport ValidateTopology(const Mesh& mesh, std::size_t maxProblems = 20);

} // namespace foam

#endif
