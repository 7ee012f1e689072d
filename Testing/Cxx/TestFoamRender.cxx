// Pictures: pixels at known places for a honeycomb and a double bubble, the colours of known
// pressures, an SVG that parses with one path per cell, a periodic tile that repeats seamlessly,
// and errors that leave no file.
#include "FoamGenerators.h"
#include "FoamGeometry.h"
#include "FoamNewton.h"
#include "FoamRender.h"
#include "FoamTestUtilities.h"
#include "FoamValidate.h"

#include <cairo.h>
#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <unistd.h>

using namespace foam;

namespace
{
std::string Temp(const std::string& name)
{
  return testing::TempDir() + "foamrender-" + std::to_string(::getpid()) + "-" + name;
}

struct Image
{
  int width = 0, height = 0;
  std::vector<std::array<int, 4>> rgba;
  std::array<int, 4> At(double x, double y) const
  {
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, this->width - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y)), 0, this->height - 1);
    return this->rgba[static_cast<std::size_t>(j) * this->width + i];
  }
};

Image ReadPNG(const std::string& path)
{
  Image img;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << path;
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS)
  {
    cairo_surface_destroy(s);
    return img;
  }
  cairo_surface_flush(s);
  img.width = cairo_image_surface_get_width(s);
  img.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int j = 0; j < img.height; ++j)
  {
    for (int i = 0; i < img.width; ++i)
    {
      const std::uint32_t p = *reinterpret_cast<const std::uint32_t*>(data + j * stride + 4 * i);
      img.rgba.push_back({ int((p >> 16) & 255), int((p >> 8) & 255), int(p & 255), int(p >> 24) });
    }
  }
  cairo_surface_destroy(s);
  return img;
}

std::array<int, 3> Expected(const std::array<double, 3>& c)
{
  return { int(std::lround(c[0] * 255)), int(std::lround(c[1] * 255)), int(std::lround(c[2] * 255)) };
}

void ExpectColour(const std::array<int, 4>& got, const std::array<int, 3>& want, const std::string& where)
{
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(got[k], want[k], 1) << where << " channel " << k;
  }
}

Vec2 Centre(const Mesh& m, Index f)
{
  Vec2 c;
  const auto hs = m.FaceHalfEdges(f);
  Vec2 p = m.junctions[m.Origin(hs[0])].pos;
  for (Index h : hs)
  {
    c = c + (1.0 / hs.size()) * p;
    p = p + m.Chord(h);
  }
  return c;
}
} // namespace

TEST(FoamRender, HoneycombPixelsInsideCellsAndOnFilms)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakePeriodicHoneycomb(6, 6, m, &err)) << err;
  RenderOptions o;
  o.width = 600;
  const std::string png = Temp("honeycomb.png");
  ASSERT_TRUE(RenderPNG(m, o, png, &err)) << err;
  const Image img = ReadPNG(png);
  int w, h;
  PictureSize(m, o, w, h);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  // Equal pressures: every cell has the middle colour of the map.
  const auto mid = Expected(ColorMap(0.5));
  for (Index f = 0; f < m.NumberOfCells(); ++f)
  {
    Vec2 c = Centre(m, f);
    c.x -= m.lx * std::floor(c.x / m.lx);
    c.y -= m.ly * std::floor(c.y / m.ly);
    double x, y;
    FoamToPixel(m, o, c, x, y);
    ExpectColour(img.At(x, y), mid, "inside cell " + std::to_string(f));
  }
  // Junctions lie on films: the film colour (black).
  for (Index v = 0; v < m.NumberOfJunctions(); v += 7)
  {
    double x, y;
    FoamToPixel(m, o, m.junctions[v].pos, x, y);
    if (x < 2 || y < 2 || x > w - 2 || y > h - 2)
    {
      continue;
    }
    const auto p = img.At(x, y);
    EXPECT_LT(p[0] + p[1] + p[2], 120) << "junction " << v;
  }
  std::remove(png.c_str());
}

TEST(FoamRender, DoubleBubbleColoursOfKnownPressures)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(2.0, 1.0, 0.00025, m, &err)) << err;
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(50)).converged);
  RenderOptions o;
  o.width = 700;
  const std::string png = Temp("double.png");
  ASSERT_TRUE(RenderPNG(m, o, png, &err)) << err;
  const Image img = ReadPNG(png);
  // The smaller cell has the higher pressure: the top of the map; the larger one the bottom.
  const Index small = m.cells[0].targetArea < m.cells[1].targetArea ? 0 : 1;
  for (Index f : { small, static_cast<Index>(1 - small) })
  {
    // A point well inside: between the middle of the shared film and of the outer film.
    Vec2 outer, shared;
    for (Index hh : m.FaceHalfEdges(f))
    {
      const Vec2 a = m.junctions[m.Origin(hh)].pos;
      const Vec2 mid = ArcPoint(a, a + m.Chord(hh), m.Bulge(hh), 0.5);
      (m.IsGhost(m.Face(Mesh::Twin(hh))) ? outer : shared) = mid;
    }
    double x, y;
    FoamToPixel(m, o, 0.5 * (outer + shared), x, y);
    ExpectColour(img.At(x, y), Expected(ColorMap(f == small ? 1.0 : 0.0)), "cell " + std::to_string(f));
    // The middle of the outer film is on a film; just outside it, the background.
    FoamToPixel(m, o, outer, x, y);
    const auto film = img.At(x, y);
    EXPECT_LT(film[0] + film[1] + film[2], 200);
    FoamToPixel(m, o, outer + 0.08 * (outer - shared), x, y);
    ExpectColour(img.At(x, y), { 255, 255, 255 }, "outside");
  }
  std::remove(png.c_str());
}

TEST(FoamRender, SvgParsesWithOnePathPerCell)
{
  GeneratorOptions g;
  g.cells = 40;
  g.seed = 2;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  // A raw Voronoi start: short films flip.
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(100, 0.05)).converged);
  RenderOptions o;
  o.ids = true;
  const std::string svg = Temp("cells.svg");
  ASSERT_TRUE(RenderSVG(m, o, svg, &err)) << err;
  vtkNew<vtkXMLDataParser> parser;
  std::ifstream in(svg);
  parser->SetStream(&in);
  ASSERT_TRUE(parser->Parse()) << "the SVG is not well-formed XML";
  vtkXMLDataElement* root = parser->GetRootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->GetName(), "svg");
  vtkXMLDataElement* cells = root->FindNestedElementWithName("g");
  ASSERT_NE(cells, nullptr);
  EXPECT_STREQ(cells->GetAttribute("id"), "cells");
  int paths = 0;
  std::set<std::string> ids;
  for (int k = 0; k < cells->GetNumberOfNestedElements(); ++k)
  {
    vtkXMLDataElement* el = cells->GetNestedElement(k);
    if (std::string(el->GetName()) == "path")
    {
      ++paths;
      ids.insert(el->GetAttribute("id"));
      const std::string d = el->GetAttribute("d");
      EXPECT_EQ(d.substr(0, 2), "M ");
      EXPECT_EQ(d.back(), 'Z');
      EXPECT_NE(d.find(" A "), std::string::npos) << "films are arcs";
    }
  }
  EXPECT_EQ(paths, m.NumberOfCells());
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(m.NumberOfCells()));
  EXPECT_TRUE(ids.count("cell-" + std::to_string(m.cells[0].id)));
  std::remove(svg.c_str());
}

TEST(FoamRender, PeriodicCellsDrawOnlyWhereTheyShow)
{
  // A relaxed 30-cell torus and one of its films made nearly straight (bulge 1e-6: a radius of
  // 10^5 periods): each cell is drawn once per lattice image that meets the tile, at most four
  // times for cells smaller than the period (the whole-radius box drew one cell 150,544 times).
  GeneratorOptions g;
  g.boundary = Boundary::Periodic;
  g.cells = 30;
  g.seed = 1;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(100, 0.05)).converged);
  // Down to a bulge of 1e-13 (a radius of 10^12 periods).
  for (const double bulge : { 1e-6, 1e-13, -1e-13 })
  {
    SCOPED_TRACE(bulge);
    m.bulges[0] = bulge;
    ASSERT_TRUE(Validate(m).Ok()) << foamtest::Problems(Validate(m));
    const std::string svg = Temp("torus-images.svg");
    ASSERT_TRUE(RenderSVG(m, RenderOptions{}, svg, &err)) << err;
    std::ifstream in(svg);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    long long paths = 0;
    for (std::size_t at = text.find("<path"); at != std::string::npos; at = text.find("<path", at + 1))
    {
      ++paths;
    }
    EXPECT_GE(paths, m.NumberOfCells());
    EXPECT_LE(paths, 4LL * m.NumberOfCells() + 20) << "paths (the legend has a few)";
    EXPECT_LT(text.size(), 200000u);
    std::remove(svg.c_str());
    const std::string png = Temp("torus-images.png");
    ASSERT_TRUE(RenderPNG(m, RenderOptions{}, png, &err)) << err;
    std::remove(png.c_str());
  }
}

TEST(FoamRender, PeriodicTileRepeatsSeamlessly)
{
  GeneratorOptions g;
  g.boundary = Boundary::Periodic;
  g.cells = 150;
  g.seed = 3;
  g.lloyd = 3;
  Mesh m;
  std::string err;
  ASSERT_TRUE(GenerateNetwork(g, m, &err)) << err;
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(60)).converged);
  RenderOptions o;
  o.width = 400;
  o.colorBy = "Sides";
  // The same foam moved by half a period in x and in y (exactly 200 pixels each way).
  Mesh shifted = m;
  for (Index v = 0; v < shifted.NumberOfJunctions(); ++v)
  {
    shifted.junctions[v].pos = shifted.junctions[v].pos + Vec2{ 0.5 * m.lx, 0.5 * m.ly };
    shifted.WrapJunction(v);
  }
  const std::string a = Temp("tile-a.png"), b = Temp("tile-b.png");
  ASSERT_TRUE(RenderPNG(m, o, a, &err)) << err;
  o.rangeMin = 0.0; // same colour range for both (Sides of the same cells)
  ASSERT_TRUE(RenderPNG(shifted, o, b, &err)) << err;
  const Image A = ReadPNG(a), B = ReadPNG(b);
  ASSERT_EQ(A.width, 400);
  ASSERT_EQ(A.height, B.height);
  ASSERT_EQ(A.height % 2, 0);
  // B is A with its halves swapped: where A's right column meets its left column (the seam of
  // the repeated tile) lies inside B, and must look like any other place.
  const int W = A.width, H = A.height;
  long long differ = 0;
  for (int j = 0; j < H; ++j)
  {
    for (int i = 0; i < W; ++i)
    {
      const auto p = A.At(i, j), q = B.At((i + W / 2) % W, (j + H / 2) % H);
      for (int k = 0; k < 3; ++k)
      {
        differ += std::abs(p[k] - q[k]) > 24;
      }
    }
  }
  EXPECT_LT(differ, W * H / 500) << "pixels that differ between the tile and its shifted copy";
  // The left and right columns (and top and bottom rows) continue each other as any two
  // neighbouring columns do.
  auto columns = [&](int i0, int i1) {
    double d = 0.0;
    for (int j = 0; j < H; ++j)
    {
      for (int k = 0; k < 3; ++k)
      {
        d += std::abs(A.At(i0, j)[k] - A.At(i1, j)[k]);
      }
    }
    return d / H;
  };
  auto rows = [&](int j0, int j1) {
    double d = 0.0;
    for (int i = 0; i < W; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        d += std::abs(A.At(i, j0)[k] - A.At(i, j1)[k]);
      }
    }
    return d / W;
  };
  double inside = 0.0;
  for (int i = 1; i < W; ++i)
  {
    inside += columns(i - 1, i) / (W - 1);
  }
  EXPECT_LT(columns(W - 1, 0), 3.0 * inside + 5.0);
  EXPECT_LT(rows(H - 1, 0), 3.0 * inside + 5.0);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(FoamRender, BadOptionsAreRefusedAndLeaveNoFile)
{
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(1.0, 1.0, 0.00025, m, &err)) << err;
  RenderOptions o;
  o.colorBy = "Temperature";
  const std::string png = Temp("bad.png");
  EXPECT_FALSE(RenderPNG(m, o, png, &err));
  EXPECT_NE(err.find("Temperature"), std::string::npos);
  EXPECT_FALSE(std::ifstream(png).good());
  o = RenderOptions();
  o.width = 3;
  EXPECT_FALSE(RenderSVG(m, o, Temp("bad.svg"), &err));
  EXPECT_FALSE(std::ifstream(Temp("bad.svg")).good());
  o = RenderOptions();
  EXPECT_FALSE(RenderPNG(m, o, "/nonexistent-folder/x.png", &err));
  EXPECT_NE(err.find("cannot write"), std::string::npos) << err;
}

TEST(FoamRender, SvgArcsRunThroughTheFilmsMidpoints)
{
  // Each SVG arc command (radius, large-arc and sweep flags) must describe the film's own arc:
  // its midpoint, computed the SVG way, is the film's midpoint mapped to pixels.
  Mesh m;
  std::string err;
  ASSERT_TRUE(MakeDoubleBubble(2.0, 1.0, 0.00025, m, &err)) << err;
  ASSERT_TRUE(RelaxNewton(m, foamtest::Newton(50)).converged);
  RenderOptions o;
  o.legend = 0;
  const std::string svg = Temp("arcs.svg");
  ASSERT_TRUE(RenderSVG(m, o, svg, &err)) << err;
  std::ifstream in(svg);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  int arcs = 0;
  for (Index f = 0; f < m.NumberOfCells(); ++f)
  {
    const std::string key = "<path id=\"cell-" + std::to_string(m.cells[f].id) + "\"";
    const auto at = s.find(key);
    ASSERT_NE(at, std::string::npos);
    const auto d0 = s.find(" d=\"", at) + 4;
    std::istringstream d(s.substr(d0, s.find('"', d0) - d0));
    std::string cmd;
    double x = 0, y = 0;
    d >> cmd >> x >> y;
    ASSERT_EQ(cmd, "M");
    // The films in the order the path takes them: from the canonical half-edge.
    Index h = m.CanonicalHalfEdge(f);
    while (d >> cmd && cmd != "Z")
    {
      const Vec2 a = m.junctions[m.Origin(h)].pos;
      const Vec2 want = ArcPoint(a, a + m.Chord(h), m.Bulge(h), 0.5);
      double wx, wy;
      FoamToPixel(m, o, want, wx, wy);
      if (cmd == "A")
      {
        double r, rx, rot, large, sweep, x2, y2;
        d >> r >> rx >> rot >> large >> sweep >> x2 >> y2;
        // The centre by the SVG specification (no rotation, equal radii).
        const double hx = 0.5 * (x - x2), hy = 0.5 * (y - y2);
        const double k2 = std::max(0.0, (r * r - hx * hx - hy * hy) / (hx * hx + hy * hy));
        const double k = (large != sweep ? 1.0 : -1.0) * std::sqrt(k2);
        const double cx = k * hy + 0.5 * (x + x2), cy = -k * hx + 0.5 * (y + y2);
        const double t1 = std::atan2(y - cy, x - cx);
        double dt = std::atan2(y2 - cy, x2 - cx) - t1;
        if (sweep == 0 && dt > 0)
        {
          dt -= 2 * Pi;
        }
        if (sweep == 1 && dt < 0)
        {
          dt += 2 * Pi;
        }
        const double mx = cx + r * std::cos(t1 + dt / 2), my = cy + r * std::sin(t1 + dt / 2);
        EXPECT_NEAR(mx, wx, 1e-6 * o.width) << "cell " << f;
        EXPECT_NEAR(my, wy, 1e-6 * o.width) << "cell " << f;
        ++arcs;
        x = x2;
        y = y2;
      }
      else
      {
        ASSERT_EQ(cmd, "L");
        d >> x >> y;
      }
      h = m.Next(h);
    }
  }
  EXPECT_GE(arcs, 4); // the two outer films (240-degree-class arcs) and the middle one twice
  std::remove(svg.c_str());
}
