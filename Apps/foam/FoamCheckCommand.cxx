// foam check: are these networks (frames, series) valid? One line per file that is not.
#include "FoamCommand.h"

#include "FoamFrame.h"
#include "FoamNetworkFile.h"
#include "FoamText.h"
#include "FoamTimeSeries.h"
#include "FoamValidate.h"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <iostream>
#include <utility>
#include <vector>

namespace foam
{
namespace app
{

int CheckCommand(int argc, char** argv)
{
  po::options_description opts("Options");
  opts.add_options()
    ("input,i", po::value<std::vector<std::string>>()->value_name("FILE"),
     "networks (.vtp) and series (.pvd: every frame it lists, with its films), also as plain "
     "arguments")
    ("quiet,q", "print only the files that are not valid");
  po::positional_options_description positional;
  positional.add("input", -1);
  po::variables_map vm;
  if (!ParseOptions("check", "FILE.vtp|SERIES.pvd ... [OPTIONS]\n\n"
        "Reads each network as every command does (the file checked before and after VTK parses\n"
        "it, the network rebuilt and validated) and prints one line on stderr for each that is\n"
        "not valid. Exit 0: all valid; 1: some are not; 2: bad options.", opts, argc, argv, vm,
        &positional))
  {
    return 0;
  }
  if (!vm.count("input"))
  {
    throw UsageError{ "no file to check (foam check FILE.vtp|SERIES.pvd ...)" };
  }
  std::vector<std::pair<std::string, std::string>> files; // a network, and its films' file or ""
  for (const std::string& in : vm["input"].as<std::vector<std::string>>())
  {
    if (EndsWith(in, ".pvd"))
    {
      std::vector<TimeSeriesWriter::Frame> frames;
      std::string error;
      if (!TimeSeriesWriter::ReadIndex(in, frames, &error))
      {
        std::cerr << "foam check: " << OneLine(error) << "\n";
        files.emplace_back("", ""); // counted as not valid
        continue;
      }
      const std::string::size_type slash = in.find_last_of('/');
      const std::string folder = slash == std::string::npos ? "" : in.substr(0, slash + 1);
      for (const auto& f : frames)
      {
        files.emplace_back(folder + f.file, f.films.empty() ? "" : folder + f.films);
      }
    }
    else
    {
      files.emplace_back(in, "");
    }
  }
  long long bad = 0, good = 0;
  for (const auto& [f, films] : files)
  {
    if (f.empty())
    {
      ++bad;
      continue;
    }
    Mesh mesh;
    std::string error;
    if (!ReadNetworkFile(f, mesh, &error))
    {
      std::cerr << "foam check: " << OneLine(error) << "\n";
      ++bad;
      continue;
    }
    const ValidationReport v = Validate(mesh);
    if (!v.Ok())
    {
      std::cerr << "foam check: " << f << ": invalid network: " << OneLine(v.Summary()) << "\n";
      ++bad;
      continue;
    }
    if (!films.empty())
    {
      vtkSmartPointer<vtkPolyData> lines = ReadPolyDataFile(films, &error);
      if (!lines || !CheckFilmsPolyData(lines, mesh, &error))
      {
        std::cerr << "foam check: " << (lines ? films + ": " : "") << OneLine(error) << "\n";
        ++bad;
        continue;
      }
    }
    ++good;
  }
  if (!vm.count("quiet"))
  {
    std::cout << "checked " << good + bad << " networks: " << good << " valid, " << bad
              << " not\n";
  }
  return bad > 0 ? 1 : 0;
}

} // namespace app
} // namespace foam
