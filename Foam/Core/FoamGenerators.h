/**
 * @file FoamGenerators.h
 * @brief Initial foam networks: random Voronoi, honeycombs and the exact small clusters.
 *
 * Every network has its lengths scaled so that the mean cell area is 1, target areas equal to its
 * cell areas (times the polydispersity factors, if any), and is reproducible from its seed.
 */
#ifndef FoamGenerators_h
#define FoamGenerators_h

#include "FoamMesh.h"

#include <cstdint>
#include <string>

namespace foam
{

enum class NetworkKind
{
  Voronoi,   ///< random (Poisson) Voronoi, free cluster in a disk or periodic square
  Honeycomb, ///< regular hexagons: periodic rectangle, or a free patch cut from the lattice
  Double,    ///< 2D double bubble (equal or unequal areas), free only
  Triple,    ///< symmetric 2D triple bubble, free only
  Flower     ///< an n-sided cell with its ring of n neighbours, free only
};

const char* NetworkKindName(NetworkKind k);
/** Parses "voronoi", "honeycomb", "double", "triple", "flower". */
bool ParseNetworkKind(const std::string& s, NetworkKind& k);

struct GeneratorOptions
{
  NetworkKind kind = NetworkKind::Voronoi;
  Boundary boundary = Boundary::Free;
  long long cells = 1000;      ///< number of cells (derived for double, triple, flower)
  std::uint64_t seed = 1;      ///< random seed (Voronoi)
  int lloyd = 0;               ///< Lloyd iterations before the network is built (Voronoi)
  double polydispersity = 0.0; ///< coefficient of variation of the target-area factors
  double areaRatio = 1.0;      ///< double bubble: area of the second cell over the first
  int sides = 5;               ///< flower: sides of the central cell
  double ghostPressure = 1.0;  ///< pressure of the atmosphere (and of all cells initially)
  double gamma = 0.00025;      ///< film tension, for the Laplace pressures of the exact clusters
};

constexpr long long MaxCells = 20000000;

/** Checks the options; a one-line reason when they are impossible. */
bool CheckGeneratorOptions(const GeneratorOptions& options, std::string* error);

/** Generates the network described by the options. */
bool GenerateNetwork(const GeneratorOptions& options, Mesh& out, std::string* error);

/**
 * Multiplies the target areas by independent log-normal factors of mean 1 and coefficient of
 * variation cv, then rescales them so that their sum is unchanged (for periodic networks it must
 * stay Lx*Ly). cv = 0 leaves them as they are.
 */
void ApplyPolydispersity(Mesh& mesh, double cv, std::uint64_t seed);

/** Scales the lengths of a network so that the mean area of its real cells is 1. */
void ScaleToUnitMeanArea(Mesh& mesh);

/**
 * The straight-film start of the network's topology (its target areas stay): every film
 * straight and every pressure the ghost's (1 on a torus), except the films of two-sided cells
 * (lenses), which keep their arcs: two straight films between the same junctions enclose
 * nothing. Returns the number of films kept curved.
 */
Index StraightenFilms(Mesh& mesh);

// The exact clusters (FOAM-PHYSICS.md), mean cell area 1, equilibrium geometry and pressures.
/** Double bubble of areas 2/(1+r) and 2r/(1+r). */
bool MakeDoubleBubble(double areaRatio, double ghostPressure, double gamma, Mesh& out,
  std::string* error);
/** Symmetric triple bubble: straight inner films at 120 degrees, semicircular outer films. */
bool MakeTripleBubble(double ghostPressure, double gamma, Mesh& out, std::string* error);
/** A regular n-gon with a ring of n four-sided cells, straight films (not an equilibrium). */
bool MakeFlower(int sides, double ghostPressure, Mesh& out, std::string* error);
/** Periodic honeycomb of nx by ny cells (ny even, nx >= 2), exact hexagons of area 1. */
bool MakePeriodicHoneycomb(int nx, int ny, Mesh& out, std::string* error);

/**
 * nx by ny copies of a periodic network side by side: a periodic network of nx Lx by ny Ly with
 * nx ny times the cells, the same films, pressures and target areas in every copy (so an
 * equilibrium stays one). BubbleIds of copy c are c * nextId + id. For benchmarks of large warm
 * frames, whose relaxation from scratch would take longer than the benchmark itself.
 */
bool TilePeriodic(const Mesh& in, int nx, int ny, Mesh& out, std::string* error);

} // namespace foam

#endif
