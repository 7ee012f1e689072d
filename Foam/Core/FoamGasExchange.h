/**
 * @file FoamGasExchange.h
 * @brief The gas exchange between cells that drives coarsening: a model with a name, its
 * parameters, the target-area changes it makes in a step and the von Neumann slope it follows.
 *
 * Models (FOAM-PHYSICS.md, "Coarsening"):
 *  - imposed (the paper's eq. 14): A*_i += (2 pi / 3) gamma kappa (n_i - 6) dt;
 *  - diffusion: A*_i += -kappa dt sum_j (p_i - p_j) s_ij over the films of i (the ghost
 *    included), s_ij the arc length; at an exact equilibrium this is von Neumann's law with the
 *    same kappa;
 *  - none: the targets stay (forced collapses alone, the paper's Figure 7).
 * Both exchanging models follow von Neumann's law dA/dt = (2 pi / 3) gamma kappa (n - 6): its slope
 * (2 pi / 3) gamma kappa is what the analysis checks. A run stores the model in every frame
 * (FoamGasModel, FoamKappa, FoamVonNeumannSlope) and a resumed run must use the same one.
 */
#ifndef FoamGasExchange_h
#define FoamGasExchange_h

#include "FoamMesh.h"

#include <string>
#include <vector>

namespace foam
{

enum class GasModel
{
  Imposed,   ///< the paper's eq. 14: target areas follow von Neumann's law
  Diffusion, ///< flux through each film from the pressure difference and the arc length
  NoExchange ///< no gas exchange (target areas stay)
};

const char* GasModelName(GasModel g);
/** Parses "imposed", "diffusion" or "none"; false otherwise. */
bool ParseGasModel(const std::string& text, GasModel& out);

/** The gas flux of FOAM-PHYSICS.md for cell f: sum_j (p_f - p_j) s_fj over its films. */
double GasFlux(const Mesh& mesh, Index f);

class GasExchange
{
public:
  GasModel model = GasModel::Imposed;
  double kappa = 100.0; ///< diffusion constant (paper: 1e-3 to 1e3)

  const char* Name() const { return GasModelName(this->model); }
  /** Why the parameters are impossible, or empty. */
  std::string Check() const;
  /** (2 pi / 3) gamma kappa: the rate of von Neumann's law per side (0 without exchange). */
  double VonNeumannSlope(double gamma) const;
  /** The target-area change of real cell f over dt (0 for the ghost). */
  double TargetChange(const Mesh& mesh, Index f, double gamma, double dt) const;
  /** The changes of every face, all from the same state. */
  void TargetChanges(const Mesh& mesh, double gamma, double dt, std::vector<double>& out) const;
  /** "diffusion (kappa 60)": for messages. */
  std::string Describe() const;
  bool operator==(const GasExchange& o) const { return this->model == o.model && this->kappa == o.kappa; }
  bool operator!=(const GasExchange& o) const { return !(*this == o); }
};

} // namespace foam

#endif
