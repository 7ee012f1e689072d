// foam render: pictures of a frame or of a series (PNG and SVG), headless.
#include "FoamCommand.h"

#include "FoamNetworkFile.h"
#include "FoamRender.h"
#include "FoamText.h"
#include "FoamTimeSeries.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace foam
{
namespace app
{

namespace
{

/** #rrggbb or #rrggbbaa. */
std::array<double, 4> ParseColor(const std::string& text, const char* option)
{
  std::array<double, 4> c = { 0, 0, 0, 1 };
  const bool ok = (text.size() == 7 || text.size() == 9) && text[0] == '#' &&
    text.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
  if (!ok)
  {
    throw UsageError{ Cat("--", option, " takes a colour as #rrggbb or #rrggbbaa (got '", text, "')") };
  }
  for (std::size_t k = 0; k + 1 < text.size() / 2 + 1 && 1 + 2 * k + 1 < text.size(); ++k)
  {
    c[k] = std::stoi(text.substr(1 + 2 * k, 2), nullptr, 16) / 255.0;
  }
  return c;
}

std::string Stem(const std::string& path)
{
  std::string s = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  return s.substr(0, s.rfind('.'));
}
} // namespace

int RenderCommand(int argc, char** argv)
{
  po::options_description opts("Options");
  opts.add_options()
    ("input,i", po::value<std::string>()->value_name("FILE"), "FILE.vtp (a frame) or FILE.pvd (a series)")
    ("output,o", po::value<std::string>()->value_name("DIR"), "folder for the pictures (required)")
    ("name", po::value<std::string>()->value_name("NAME"),
     "file names: NAME.png / NAME.svg, or NAME_000000.png ... for a series (default: the input's name)")
    ("color-by", po::value<std::string>()->default_value("Pressure")->value_name("Q"),
     "cell quantity for the colours: Pressure | Sides | Area | TargetArea | BubbleId")
    ("range", po::value<std::string>()->value_name("MIN,MAX"),
     "colour range (default: the cells' range; for a series, the 1st to 99th percentile of "
     "the cells of all its frames)")
    ("width", po::value<int>()->default_value(800)->value_name("W"), "pixels")
    ("height", po::value<int>()->default_value(0)->value_name("H"), "pixels (0: from the aspect ratio)")
    ("line-width", po::value<double>()->default_value(1.5)->value_name("L"), "film width in pixels")
    ("background", po::value<std::string>()->default_value("#ffffff")->value_name("#RRGGBB[AA]"), "background colour")
    ("film-color", po::value<std::string>()->default_value("#000000")->value_name("#RRGGBB"), "film colour")
    ("transparent", "no background (PNG alpha 0)")
    ("legend", po::value<std::string>()->default_value("auto")->value_name("on|off|auto"),
     "colour legend (auto: on for free clusters, off for periodic tiles)")
    ("ids", "write each cell's BubbleId")
    ("format", po::value<std::string>()->default_value("png,svg")->value_name("png,svg"), "what to write")
    ("quiet,q", "print nothing but errors");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!ParseOptions("render", "FILE.vtp|FILE.pvd -o DIR [OPTIONS]", opts, argc, argv, vm, &positional))
  {
    return 0;
  }
  if (!vm.count("input"))
  {
    throw UsageError{ "no input (foam render FILE.vtp|FILE.pvd -o DIR)" };
  }
  if (!vm.count("output"))
  {
    throw UsageError{ "the option '--output' (-o DIR) is required" };
  }
  const std::string input = vm["input"].as<std::string>(), dir = vm["output"].as<std::string>();
  const bool series = EndsWith(input, ".pvd");
  if (!series && !EndsWith(input, ".vtp"))
  {
    throw UsageError{ "the input must be a .vtp frame or a .pvd series (got '" + input + "')" };
  }
  RenderOptions o;
  o.colorBy = vm["color-by"].as<std::string>();
  o.width = vm["width"].as<int>();
  o.height = vm["height"].as<int>();
  o.lineWidth = vm["line-width"].as<double>();
  o.background = ParseColor(vm["background"].as<std::string>(), "background");
  const auto film = ParseColor(vm["film-color"].as<std::string>(), "film-color");
  o.filmColor = { film[0], film[1], film[2] };
  o.transparent = vm.count("transparent") > 0;
  o.ids = vm.count("ids") > 0;
  const std::string legend = vm["legend"].as<std::string>();
  if (legend != "on" && legend != "off" && legend != "auto")
  {
    throw UsageError{ "--legend takes on, off or auto (got '" + legend + "')" };
  }
  o.legend = legend == "on" ? 1 : (legend == "off" ? 0 : -1);
  bool fixedRange = false;
  if (vm.count("range"))
  {
    const std::string r = vm["range"].as<std::string>();
    const auto comma = r.find(',');
    try
    {
      std::size_t used = 0;
      o.rangeMin = std::stod(r.substr(0, comma), &used);
      o.rangeMax = std::stod(r.substr(comma + 1));
      fixedRange = comma != std::string::npos && o.rangeMin < o.rangeMax;
    }
    catch (const std::exception&)
    {
      fixedRange = false;
    }
    if (!fixedRange)
    {
      throw UsageError{ "--range takes MIN,MAX with MIN < MAX (got '" + r + "')" };
    }
  }
  const std::string format = vm["format"].as<std::string>();
  const bool png = format.find("png") != std::string::npos, svg = format.find("svg") != std::string::npos;
  if (!png && !svg)
  {
    throw UsageError{ "--format takes png, svg or png,svg (got '" + format + "')" };
  }
  std::string error;
  if (!CheckRenderOptions(o, &error))
  {
    throw UsageError{ error };
  }
  const std::string name = vm.count("name") ? vm["name"].as<std::string>() : Stem(input);
  if (name.empty() || name.find('/') != std::string::npos)
  {
    throw UsageError{ "--name must be a plain file name" };
  }

  // Every frame is read (and the colour range taken over all of them) before anything is written.
  std::vector<std::string> files;
  std::vector<TimeSeriesWriter::Frame> frames;
  if (series)
  {
    if (!TimeSeriesWriter::ReadIndex(input, frames, &error))
    {
      throw UsageError{ error };
    }
    if (frames.empty())
    {
      throw UsageError{ input + " lists no frame" };
    }
    const std::string folder = TimeSeriesWriter::FolderOf(input);
    for (const auto& f : frames)
    {
      files.push_back(folder + "/" + f.file);
    }
  }
  else
  {
    files.push_back(input);
  }
  double lo = 1e300, hi = -1e300;
  std::vector<double> values; // of every cell of every frame, for a series' colour range
  for (const std::string& f : files)
  {
    Mesh m;
    if (!ReadNetworkFile(f, m, &error))
    {
      throw UsageError{ error };
    }
    double a, b;
    ValueRange(m, o.colorBy, a, b);
    lo = std::min(lo, a);
    hi = std::max(hi, b);
    if (series)
    {
      for (Index c = 0; c < m.NumberOfFaces(); ++c)
      {
        if (!m.IsGhost(c))
        {
          values.push_back(CellValue(m, c, o.colorBy));
        }
      }
    }
  }
  if (!fixedRange && series && !values.empty())
  {
    // One range for the whole series (no flicker), from the 1st to the 99th percentile of all
    // the cells it shows, so that the last few tiny bubbles do not wash out the rest.
    auto at = [&](double q) {
      auto it = values.begin() + static_cast<std::ptrdiff_t>(q * (values.size() - 1));
      std::nth_element(values.begin(), it, values.end());
      return *it;
    };
    o.rangeMin = at(0.01);
    o.rangeMax = at(0.99);
    if (!(o.rangeMax > o.rangeMin))
    {
      o.rangeMin = lo;
      o.rangeMax = hi;
    }
  }
  std::string folderError;
  if (!MakeFolders(dir, &folderError))
  {
    throw UsageError{ folderError };
  }
  std::ostringstream index;
  index << "frame,step,time,png,svg\n" << std::setprecision(17);
  for (std::size_t k = 0; k < files.size(); ++k)
  {
    Mesh m;
    if (!ReadNetworkFile(files[k], m, &error))
    {
      throw UsageError{ error };
    }
    std::ostringstream base;
    base << dir << "/" << name;
    if (series)
    {
      base << "_" << std::setw(6) << std::setfill('0') << k; // consecutive, as video tools want
    }
    if (png && !RenderPNG(m, o, base.str() + ".png", &error))
    {
      throw UsageError{ error };
    }
    if (svg && !RenderSVG(m, o, base.str() + ".svg", &error))
    {
      throw UsageError{ error };
    }
    if (series)
    {
      const std::string stem = base.str().substr(dir.size() + 1);
      index << k << "," << frames[k].step << "," << frames[k].time << "," << (png ? stem + ".png" : "")
            << "," << (svg ? stem + ".svg" : "") << "\n";
    }
  }
  if (series && !WriteTextFile(dir + "/" + name + "_frames.csv", index.str(), &error))
  {
    throw UsageError{ error };
  }
  if (!vm.count("quiet"))
  {
    std::cout << "wrote " << files.size() << (files.size() == 1 ? " picture" : " pictures") << " to "
              << dir << " (coloured by " << o.colorBy << ", range " << (series || fixedRange ? o.rangeMin : lo)
              << " to " << (series || fixedRange ? o.rangeMax : hi) << ")"
              << (series ? "; a video: ffmpeg -i " + dir + "/" + name + "_%06d.png foam.mp4" : "") << "\n";
  }
  return 0;
}

} // namespace app
} // namespace foam
