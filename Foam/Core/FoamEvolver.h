/**
 * @file FoamEvolver.h
 * @brief The network as a Surface Evolver datafile (string model, arc mode), so that the same
 * network can be relaxed by both programs (FOAM-PHYSICS.md, "Comparing with Surface Evolver").
 *
 * The datafile declares STRING, SPACE_DIMENSION 2 and QUADRATIC with circular_arc_length and
 * circular_arc_area (one edge per film, an arc through its ends and its midpoint: the same
 * discretisation as ours), TORUS_FILLED with the periods for a torus. Vertices are the junctions
 * and the films' arc midpoints; edges the films (tension 1, torus wraps from the lattice offsets);
 * faces the real cells, counter-clockwise; bodies the cells with their target areas as volumes.
 * The atmosphere is no face (pressure 0 outside). Evolver's total_energy is then the total film
 * length, which is our energy / (2 gamma).
 */
#ifndef FoamEvolver_h
#define FoamEvolver_h

#include "FoamMesh.h"

#include <string>

namespace foam
{

/**
 * Writes the datafile; false with a one-line reason (e.g. a film that wraps twice). With
 * `quadratic` false the datafile is in Evolver's linear model (no midpoints: every film its
 * chord, which the `quadratic` command turns into arcs later; the arc methods are declared all
 * the same): a raw network's tiny edges are then no free arcs whose midpoints can balloon. The
 * films of a two-sided cell (a lens) are then two edges each, split at the arc's midpoint (edge
 * NumberOfFilms() + e + 1 is film e's second half), or the lens would enclose no area.
 */
bool WriteEvolverDatafile(
  const Mesh& mesh, const std::string& path, std::string* error, bool quadratic = true);

} // namespace foam

#endif
