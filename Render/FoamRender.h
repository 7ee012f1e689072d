/**
 * @file FoamRender.h
 * @brief Pictures of a foam: PNG (Cairo) and SVG, films drawn as exact circular arcs.
 *
 * Cells are flat-shaded by a cell quantity (Pressure by default, as in the paper's Figure 8;
 * also Sides, Area, TargetArea, BubbleId), films are stroked arcs. A free cluster is fitted into
 * the picture with a margin and a colour legend beside it; a periodic foam is drawn as its
 * rectangle exactly, each cell at every lattice image that shows, so that the picture is a tile
 * that repeats seamlessly (a texture; no legend unless asked for). Nothing needs a display: Cairo
 * draws into an image in memory and the SVG is written as text, one <path> per cell (its id is
 * cell-BUBBLEID; a periodic cell that crosses the rectangle's edge has one path per image that
 * shows).
 */
#ifndef FoamRender_h
#define FoamRender_h

#include "FoamMesh.h"

#include <array>
#include <string>

namespace foam
{

struct RenderOptions
{
  int width = 800;             ///< pixels (legend included)
  int height = 0;              ///< pixels; 0: from the foam's aspect ratio
  std::string colorBy = "Pressure"; ///< Pressure | Sides | Area | TargetArea | BubbleId
  /** Colour range; equal values (default): the range of the cells of this frame. */
  double rangeMin = 0.0, rangeMax = 0.0;
  double lineWidth = 1.5;      ///< film width in pixels
  std::array<double, 4> background = { 1.0, 1.0, 1.0, 1.0 }; ///< RGBA in [0, 1]
  std::array<double, 3> filmColor = { 0.0, 0.0, 0.0 };
  bool transparent = false;    ///< no background (alpha 0)
  int legend = -1;             ///< 1 on, 0 off, -1: on for free clusters, off for periodic tiles
  bool ids = false;            ///< write each cell's BubbleId at its centre
  int margin = 10;             ///< pixels around a free cluster
};

/** Names of the quantities colorBy accepts. */
bool IsColorQuantity(const std::string& name);

/** Checks the options; a one-line reason when they are impossible. */
bool CheckRenderOptions(const RenderOptions& options, std::string* error);

/** The colour map (cool to warm, Moreland's diverging map; discrete for Sides), t in [0, 1]. */
std::array<double, 3> ColorMap(double t);

/** The value of the colour quantity for cell f. */
double CellValue(const Mesh& mesh, Index f, const std::string& quantity);

/** The range of the quantity over the real cells of the mesh. */
void ValueRange(const Mesh& mesh, const std::string& quantity, double& min, double& max);

/** Writes the picture as PNG, atomically. */
bool RenderPNG(const Mesh& mesh, const RenderOptions& options, const std::string& path,
  std::string* error);

/** Writes the picture as SVG, atomically. */
bool RenderSVG(const Mesh& mesh, const RenderOptions& options, const std::string& path,
  std::string* error);

/** Where a foam point lands in the picture (pixel coordinates, y down). */
void FoamToPixel(const Mesh& mesh, const RenderOptions& options, Vec2 point, double& x, double& y);

/** The picture's size in pixels for these options (what RenderPNG/RenderSVG draw). */
void PictureSize(const Mesh& mesh, const RenderOptions& options, int& width, int& height);

} // namespace foam

#endif
