#include "FoamRender.h"

#include "FoamGeometry.h"
#include "FoamNetworkFile.h"
#include "FoamText.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

namespace foam
{

namespace
{
/** One piece of a cell boundary: a straight segment or a circular arc, in foam coordinates. */
struct Piece
{
  Vec2 a, b;
  bool arc = false;
  Vec2 centre;
  double radius = 0.0;
  double angleA = 0.0, angleB = 0.0;
  bool clockwise = false; ///< from a to b, in foam coordinates (y up)
  bool large = false;     ///< more than a semicircle
};

/** The boundary of face f from the unwrapped position `start` of its canonical half-edge. */
std::vector<Piece> CellPieces(const Mesh& m, Index f, Vec2 start)
{
  std::vector<Piece> pieces;
  const Index first = m.CanonicalHalfEdge(f);
  Index h = first;
  Vec2 a = start;
  do
  {
    Piece p;
    p.a = a;
    p.b = a + m.Chord(h);
    const double theta = m.Bulge(h);
    const Vec2 c = p.b - p.a;
    const double L = std::hypot(c.x, c.y);
    if (std::abs(theta) > 1e-9 && L > 0.0)
    {
      // Bulge > 0: the arc lies right of a->b; the centre sits on the bisector at
      // (L/2) / tan(theta) to the left (to the right past the semicircle).
      const Vec2 mid = 0.5 * (p.a + p.b);
      const Vec2 left{ -c.y / L, c.x / L };
      p.arc = true;
      p.centre = mid + (0.5 * L / std::tan(theta)) * left;
      p.radius = 0.5 * L / std::abs(std::sin(theta));
      p.angleA = std::atan2(p.a.y - p.centre.y, p.a.x - p.centre.x);
      p.angleB = std::atan2(p.b.y - p.centre.y, p.b.x - p.centre.x);
      p.clockwise = theta < 0.0; // an arc right of a->b turns counter-clockwise about its centre
      p.large = std::abs(theta) > Pi / 2;
    }
    pieces.push_back(p);
    a = p.b;
    h = m.Next(h);
  } while (h != first);
  return pieces;
}

/** Foam bounds of the picture: the cluster's bounding box, or the periodic rectangle. */
void Bounds(const Mesh& m, double& x0, double& y0, double& x1, double& y1)
{
  if (m.IsPeriodic())
  {
    x0 = 0.0;
    y0 = 0.0;
    x1 = m.lx;
    y1 = m.ly;
    return;
  }
  x0 = y0 = 1e300;
  x1 = y1 = -1e300;
  for (Index e = 0; e < m.NumberOfFilms(); ++e)
  {
    const Vec2 a = m.junctions[m.Origin(2 * e)].pos, b = a + m.Chord(2 * e);
    for (int k = 0; k <= 16; ++k)
    {
      const Vec2 p = ArcPoint(a, b, m.bulges[e], k / 16.0);
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  }
}

bool UseLegend(const Mesh& m, const RenderOptions& o)
{
  return o.legend == 1 || (o.legend == -1 && !m.IsPeriodic());
}

/** Picture geometry: foam point -> pixel. */
struct Frame
{
  int width = 0, height = 0;
  int drawWidth = 0;  ///< pixels of the foam part (the legend is to its right)
  double scale = 1.0, x0 = 0.0, y0 = 0.0, offsetX = 0.0, offsetY = 0.0;
  double X(double x) const { return this->offsetX + (x - this->x0) * this->scale; }
  double Y(double y) const { return this->offsetY - (y - this->y0) * this->scale; }
};

Frame MakeFrame(const Mesh& m, const RenderOptions& o)
{
  Frame f;
  double x0, y0, x1, y1;
  Bounds(m, x0, y0, x1, y1);
  const double w = std::max(x1 - x0, 1e-300), h = std::max(y1 - y0, 1e-300);
  const bool legend = UseLegend(m, o);
  f.width = o.width;
  f.drawWidth = legend ? std::max(1, static_cast<int>(std::lround(o.width * 0.82))) : o.width;
  const int margin = m.IsPeriodic() ? 0 : o.margin;
  const double avail = std::max(1, f.drawWidth - 2 * margin);
  if (o.height > 0)
  {
    f.height = o.height;
    f.scale = std::min(avail / w, std::max(1, o.height - 2 * margin) / h);
  }
  else
  {
    f.scale = avail / w;
    f.height = std::max(1, static_cast<int>(std::lround(h * f.scale)) + 2 * margin);
  }
  if (m.IsPeriodic() && o.height <= 0)
  {
    // The tile maps the rectangle exactly onto the pixels (scale in x and y the same).
    f.height = std::max(1, static_cast<int>(std::lround(h * f.scale)));
  }
  f.x0 = x0;
  f.y0 = y0;
  f.offsetX = 0.5 * (f.drawWidth - w * f.scale);
  f.offsetY = 0.5 * (f.height + h * f.scale);
  return f;
}

/** The lattice images of a periodic cell that show in the rectangle (offsets in periods). */
std::vector<Vec2> Images(const Mesh& m, Vec2 start, const std::vector<Piece>& pieces)
{
  if (!m.IsPeriodic())
  {
    return { Vec2{ 0.0, 0.0 } };
  }
  // The cell's own extent: the ends of its films and, of an arc, the points where it is
  // furthest left, right, down or up if it passes them (a whole-radius box made a nearly
  // straight film, of huge radius, show in thousands of tiles).
  double x0 = start.x, x1 = start.x, y0 = start.y, y1 = start.y;
  auto include = [&](Vec2 q) {
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  };
  for (const Piece& p : pieces)
  {
    include(p.a);
    include(p.b);
    if (!p.arc)
    {
      continue;
    }
    // Angles measured along the arc's own direction from its start.
    auto along = [&](double to) {
      const double d = p.clockwise ? p.angleA - to : to - p.angleA;
      return d - 2.0 * Pi * std::floor(d / (2.0 * Pi));
    };
    const double span = along(p.angleB);
    for (int k = 0; k < 4; ++k)
    {
      const double phi = 0.5 * Pi * k;
      if (along(phi) <= span)
      {
        include(p.centre + p.radius * Vec2{ std::cos(phi), std::sin(phi) });
      }
    }
  }
  std::vector<Vec2> images;
  for (int i = static_cast<int>(std::floor(-x1 / m.lx)); i <= static_cast<int>(std::ceil((m.lx - x0) / m.lx)); ++i)
  {
    for (int j = static_cast<int>(std::floor(-y1 / m.ly)); j <= static_cast<int>(std::ceil((m.ly - y0) / m.ly)); ++j)
    {
      if (x1 + i * m.lx > 0.0 && x0 + i * m.lx < m.lx && y1 + j * m.ly > 0.0 && y0 + j * m.ly < m.ly)
      {
        images.push_back({ i * m.lx, j * m.ly });
      }
    }
  }
  return images;
}

std::string Hex(const std::array<double, 3>& c)
{
  std::ostringstream s;
  s << "#" << std::hex << std::setfill('0');
  for (double v : c)
  {
    s << std::setw(2) << static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
  }
  return s.str();
}

std::string Format(double v)
{
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

void Range(const Mesh& m, const RenderOptions& o, double& lo, double& hi)
{
  if (o.rangeMax > o.rangeMin)
  {
    lo = o.rangeMin;
    hi = o.rangeMax;
    return;
  }
  ValueRange(m, o.colorBy, lo, hi);
}

double Normalized(double v, double lo, double hi)
{
  return hi > lo ? std::clamp((v - lo) / (hi - lo), 0.0, 1.0) : 0.5;
}

std::array<double, 3> CellColor(const Mesh& m, Index f, const RenderOptions& o, double lo, double hi)
{
  return ColorMap(Normalized(CellValue(m, f, o.colorBy), lo, hi));
}

/** Id labels: a third of a typical cell's width, between 6 and 20 pixels. */
double LabelSize(const Mesh& m, double scale)
{
  double area = 0.0;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    area += m.IsGhost(f) ? 0.0 : m.cells[f].targetArea;
  }
  const double mean = m.NumberOfCells() ? area / m.NumberOfCells() : 1.0;
  return std::clamp(0.3 * scale * std::sqrt(std::max(mean, 0.0)), 6.0, 20.0);
}

/** What is drawn of a real cell: its outline from its canonical half-edge, the lattice images
 *  that show (one, at no shift, for free clusters) and where its label goes. */
struct CellDrawing
{
  Index face = None;
  std::vector<Piece> pieces;
  std::vector<Vec2> images;
  Vec2 centre;
};

std::vector<CellDrawing> Drawings(const Mesh& m)
{
  std::vector<CellDrawing> cells;
  cells.reserve(m.NumberOfCells());
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (m.IsGhost(f))
    {
      continue;
    }
    CellDrawing d;
    d.face = f;
    const Vec2 start = m.junctions[m.Origin(m.CanonicalHalfEdge(f))].pos;
    d.pieces = CellPieces(m, f, start);
    d.images = Images(m, start, d.pieces);
    // The label's place: the mean of the films' midpoints (the corners alone coincide for the
    // two cells of a double bubble).
    Index h = m.CanonicalHalfEdge(f);
    for (const Piece& p : d.pieces)
    {
      d.centre = d.centre + (1.0 / d.pieces.size()) * ArcPoint(p.a, p.b, m.Bulge(h), 0.5);
      h = m.Next(h);
    }
    cells.push_back(std::move(d));
  }
  return cells;
}

/** The legend's colour bar, right of the foam. */
struct LegendBox
{
  double x, w, top, bottom;
};

LegendBox Legend(const Frame& fr)
{
  return { fr.drawWidth + 0.15 * (fr.width - fr.drawWidth), 0.25 * (fr.width - fr.drawWidth),
    0.15 * fr.height, 0.85 * fr.height };
}
} // namespace

bool IsColorQuantity(const std::string& q)
{
  return q == "Pressure" || q == "Sides" || q == "Area" || q == "TargetArea" || q == "BubbleId";
}

bool CheckRenderOptions(const RenderOptions& o, std::string* error)
{
  if (!IsColorQuantity(o.colorBy))
  {
    return Fail(error, "cannot colour by '" + o.colorBy +
        "' (Pressure, Sides, Area, TargetArea or BubbleId)");
  }
  if (o.width < 16 || o.width > 20000 || o.height < 0 || o.height > 20000)
  {
    return Fail(error, "the picture must be 16 to 20000 pixels wide and at most 20000 high");
  }
  if (!(o.lineWidth >= 0.0) || !std::isfinite(o.lineWidth) || o.lineWidth > 1000.0)
  {
    return Fail(error, "the line width must be between 0 and 1000 pixels");
  }
  if (!std::isfinite(o.rangeMin) || !std::isfinite(o.rangeMax) || o.rangeMin > o.rangeMax)
  {
    return Fail(error, "the colour range must be two finite numbers, the first not above the second");
  }
  for (double c : o.background)
  {
    if (!(c >= 0.0 && c <= 1.0))
    {
      return Fail(error, "colours must have components between 0 and 1");
    }
  }
  for (double c : o.filmColor)
  {
    if (!(c >= 0.0 && c <= 1.0))
    {
      return Fail(error, "colours must have components between 0 and 1");
    }
  }
  if (o.margin < 0 || o.margin > 10000)
  {
    return Fail(error, "the margin must be between 0 and 10000 pixels");
  }
  return true;
}

std::array<double, 3> ColorMap(double t)
{
  // Moreland's cool-to-warm, by linear interpolation between its tabulated points.
  static const double table[][4] = { { 0.0, 0.230, 0.299, 0.754 }, { 0.25, 0.552, 0.690, 0.996 },
    { 0.5, 0.865, 0.865, 0.865 }, { 0.75, 0.958, 0.604, 0.482 }, { 1.0, 0.706, 0.016, 0.150 } };
  t = std::clamp(t, 0.0, 1.0);
  for (int k = 0; k < 4; ++k)
  {
    if (t <= table[k + 1][0])
    {
      const double u = (t - table[k][0]) / (table[k + 1][0] - table[k][0]);
      return { table[k][1] + u * (table[k + 1][1] - table[k][1]),
        table[k][2] + u * (table[k + 1][2] - table[k][2]),
        table[k][3] + u * (table[k + 1][3] - table[k][3]) };
    }
  }
  return { table[4][1], table[4][2], table[4][3] };
}

double CellValue(const Mesh& m, Index f, const std::string& q)
{
  if (q == "Sides")
  {
    return m.Sides(f);
  }
  if (q == "Area")
  {
    return CellArea(m, f);
  }
  if (q == "TargetArea")
  {
    return m.cells[f].targetArea;
  }
  if (q == "BubbleId")
  {
    return static_cast<double>(m.cells[f].id);
  }
  return m.cells[f].pressure;
}

void ValueRange(const Mesh& m, const std::string& q, double& lo, double& hi)
{
  lo = 1e300;
  hi = -1e300;
  for (Index f = 0; f < m.NumberOfFaces(); ++f)
  {
    if (!m.IsGhost(f))
    {
      const double v = CellValue(m, f, q);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi)
  {
    lo = hi = 0.0;
  }
}

void FoamToPixel(const Mesh& m, const RenderOptions& o, Vec2 p, double& x, double& y)
{
  const Frame f = MakeFrame(m, o);
  x = f.X(p.x);
  y = f.Y(p.y);
}

void PictureSize(const Mesh& m, const RenderOptions& o, int& width, int& height)
{
  const Frame f = MakeFrame(m, o);
  width = f.width;
  height = f.height;
}

bool RenderPNG(const Mesh& m, const RenderOptions& o, const std::string& path, std::string* error)
{
  if (!CheckRenderOptions(o, error))
  {
    return false;
  }
  const Frame fr = MakeFrame(m, o);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, fr.width, fr.height);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
  {
    cairo_surface_destroy(surface);
    return Fail(error, Cat("cannot make a picture of ", fr.width, " x ", fr.height, " pixels"));
  }
  cairo_t* cr = cairo_create(surface);
  if (!o.transparent)
  {
    cairo_set_source_rgba(cr, o.background[0], o.background[1], o.background[2], o.background[3]);
    cairo_paint(cr);
  }
  double lo, hi;
  Range(m, o, lo, hi);
  // Clip the foam part (the periodic tile is exactly its rectangle).
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, fr.drawWidth, fr.height);
  cairo_clip(cr);
  auto trace = [&](const std::vector<Piece>& pieces, Vec2 shift) {
    cairo_new_path(cr);
    cairo_move_to(cr, fr.X(pieces[0].a.x + shift.x), fr.Y(pieces[0].a.y + shift.y));
    for (const Piece& p : pieces)
    {
      if (!p.arc)
      {
        cairo_line_to(cr, fr.X(p.b.x + shift.x), fr.Y(p.b.y + shift.y));
        continue;
      }
      // Pixel y points down, so foam angles become -angle; the picture keeps the foam's
      // orientation, and a clockwise arc is cairo_arc's increasing-angle direction in pixels.
      const double cx = fr.X(p.centre.x + shift.x), cy = fr.Y(p.centre.y + shift.y);
      const double r = p.radius * fr.scale;
      const double a0 = -p.angleA, a1 = -p.angleB;
      if (p.clockwise)
      {
        cairo_arc(cr, cx, cy, r, a0, a1);
      }
      else
      {
        cairo_arc_negative(cr, cx, cy, r, a0, a1);
      }
    }
    cairo_close_path(cr);
  };
  cairo_set_line_width(cr, o.lineWidth);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const std::vector<CellDrawing> cells = Drawings(m);
  for (int pass = 0; pass < 2; ++pass)
  {
    for (const CellDrawing& d : cells)
    {
      for (const Vec2& shift : d.images)
      {
        trace(d.pieces, shift);
        if (pass == 0)
        {
          const auto c = CellColor(m, d.face, o, lo, hi);
          cairo_set_source_rgb(cr, c[0], c[1], c[2]);
          cairo_fill(cr);
        }
        else if (o.lineWidth > 0.0)
        {
          cairo_set_source_rgb(cr, o.filmColor[0], o.filmColor[1], o.filmColor[2]);
          cairo_stroke(cr);
        }
      }
    }
  }
  if (o.ids)
  {
    cairo_set_source_rgb(cr, o.filmColor[0], o.filmColor[1], o.filmColor[2]);
    cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, LabelSize(m, fr.scale));
    for (const CellDrawing& d : cells)
    {
      const std::string label = std::to_string(m.cells[d.face].id);
      cairo_text_extents_t ext;
      cairo_text_extents(cr, label.c_str(), &ext);
      for (const Vec2& shift : d.images)
      {
        cairo_move_to(cr, fr.X(d.centre.x + shift.x) - 0.5 * ext.width,
          fr.Y(d.centre.y + shift.y) + 0.5 * ext.height);
        cairo_show_text(cr, label.c_str());
      }
    }
  }
  cairo_restore(cr);
  if (UseLegend(m, o))
  {
    // A vertical bar at the right with the range's ends and the quantity's name.
    const auto [x, w, top, bottom] = Legend(fr);
    const int steps = 256;
    for (int k = 0; k < steps; ++k)
    {
      const auto c = ColorMap((k + 0.5) / steps);
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      const double y1 = bottom - (bottom - top) * k / steps, y0 = bottom - (bottom - top) * (k + 1) / steps;
      cairo_rectangle(cr, x, y0, w, y1 - y0 + 0.5);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, o.filmColor[0], o.filmColor[1], o.filmColor[2]);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x, top, w, bottom - top);
    cairo_stroke(cr);
    cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, std::max(8.0, fr.height / 50.0));
    cairo_move_to(cr, x, top - 0.4 * std::max(8.0, fr.height / 50.0));
    cairo_show_text(cr, o.colorBy.c_str());
    cairo_move_to(cr, x + w + 3, top + 4);
    cairo_show_text(cr, Format(hi).c_str());
    cairo_move_to(cr, x + w + 3, bottom + 4);
    cairo_show_text(cr, Format(lo).c_str());
  }
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  const bool ok = WriteFileAtomically(path, [&](const std::string& tmp) {
    return cairo_surface_write_to_png(surface, tmp.c_str()) == CAIRO_STATUS_SUCCESS;
  }, error);
  cairo_surface_destroy(surface);
  return ok;
}

bool RenderSVG(const Mesh& m, const RenderOptions& o, const std::string& path, std::string* error)
{
  if (!CheckRenderOptions(o, error))
  {
    return false;
  }
  const Frame fr = MakeFrame(m, o);
  double lo, hi;
  Range(m, o, lo, hi);
  std::ostringstream s;
  s << std::setprecision(10);
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fr.width << "\" height=\"" << fr.height
    << "\" viewBox=\"0 0 " << fr.width << " " << fr.height << "\">\n";
  if (!o.transparent)
  {
    s << "<rect width=\"100%\" height=\"100%\" fill=\""
      << Hex({ o.background[0], o.background[1], o.background[2] }) << "\" fill-opacity=\""
      << o.background[3] << "\"/>\n";
  }
  s << "<defs><clipPath id=\"foam\"><rect x=\"0\" y=\"0\" width=\"" << fr.drawWidth << "\" height=\""
    << fr.height << "\"/></clipPath></defs>\n";
  s << "<g id=\"cells\" clip-path=\"url(#foam)\" stroke=\"" << Hex(o.filmColor) << "\" stroke-width=\""
    << o.lineWidth << "\" stroke-linejoin=\"round\">\n";
  const std::vector<CellDrawing> cells = Drawings(m);
  for (const CellDrawing& d : cells)
  {
    const Index f = d.face;
    const std::vector<Piece>& pieces = d.pieces;
    const std::vector<Vec2>& images = d.images;
    for (const Vec2& shift : images)
    {
      s << "<path id=\"cell-" << m.cells[f].id;
      if (images.size() > 1)
      {
        s << "-" << std::lround(shift.x / m.lx) << "_" << std::lround(shift.y / m.ly);
      }
      s << "\" fill=\"" << Hex(CellColor(m, f, o, lo, hi)) << "\" d=\"M " << fr.X(pieces[0].a.x + shift.x)
        << " " << fr.Y(pieces[0].a.y + shift.y);
      for (const Piece& p : pieces)
      {
        const double x = fr.X(p.b.x + shift.x), y = fr.Y(p.b.y + shift.y);
        if (p.arc)
        {
          const double r = p.radius * fr.scale;
          // SVG's sweep flag 1 is clockwise on screen, and the picture keeps the foam's
          // orientation (y is flipped with the pixel axis).
          s << " A " << r << " " << r << " 0 " << (p.large ? 1 : 0) << " " << (p.clockwise ? 1 : 0)
            << " " << x << " " << y;
        }
        else
        {
          s << " L " << x << " " << y;
        }
      }
      s << " Z\"/>\n";
    }
  }
  s << "</g>\n";
  if (o.ids)
  {
    s << "<g id=\"ids\" font-family=\"sans-serif\" font-size=\"" << LabelSize(m, fr.scale)
      << "\" text-anchor=\"middle\" clip-path=\"url(#foam)\">\n";
    for (const CellDrawing& d : cells)
    {
      for (const Vec2& shift : d.images)
      {
        s << "<text x=\"" << fr.X(d.centre.x + shift.x) << "\" y=\"" << fr.Y(d.centre.y + shift.y) << "\">"
          << m.cells[d.face].id << "</text>\n";
      }
    }
    s << "</g>\n";
  }
  if (UseLegend(m, o))
  {
    const auto [x, w, top, bottom] = Legend(fr);
    s << "<defs><linearGradient id=\"legend-gradient\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">\n";
    for (int k = 0; k <= 8; ++k)
    {
      s << "<stop offset=\"" << k / 8.0 << "\" stop-color=\"" << Hex(ColorMap(k / 8.0)) << "\"/>\n";
    }
    s << "</linearGradient></defs>\n<g id=\"legend\" font-family=\"sans-serif\" font-size=\""
      << std::max(8.0, fr.height / 50.0) << "\">\n"
      << "<rect x=\"" << x << "\" y=\"" << top << "\" width=\"" << w << "\" height=\"" << bottom - top
      << "\" fill=\"url(#legend-gradient)\" stroke=\"" << Hex(o.filmColor) << "\"/>\n"
      << "<text x=\"" << x << "\" y=\"" << top - 6 << "\">" << o.colorBy << "</text>\n"
      << "<text x=\"" << x + w + 3 << "\" y=\"" << top + 4 << "\">" << Format(hi) << "</text>\n"
      << "<text x=\"" << x + w + 3 << "\" y=\"" << bottom + 4 << "\">" << Format(lo) << "</text>\n"
      << "</g>\n";
  }
  s << "</svg>\n";
  return WriteTextFile(path, s.str(), error);
}

} // namespace foam
