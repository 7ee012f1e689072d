// foam export: a network in another program's format (Surface Evolver's datafile).
#include "FoamCommand.h"

#include "FoamEvolver.h"
#include "FoamNetworkFile.h"

#include <iostream>

namespace foam
{
namespace app
{

int ExportCommand(int argc, char** argv)
{
  po::options_description opts("Options");
  opts.add_options()
    ("input,i", po::value<std::string>()->value_name("IN.vtp"), "the network (or first argument)")
    ("output,o", po::value<std::string>()->value_name("OUT.fe"),
     "Surface Evolver datafile: string model in arc mode (quadratic, circular_arc_length and "
     "circular_arc_area), one edge per film, one body per cell with its target area; "
     "total_energy is the total film length (required)")
    ("model", po::value<std::string>()->default_value("quadratic")->value_name("M"),
     "quadratic (arcs through each film's midpoint: the network as it is) | linear (chords: a "
     "straight-film start whose tiny edges Evolver's gradient steps cannot balloon; its "
     "'quadratic' command makes arcs later)")
    ("quiet,q", "print nothing on success");
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!ParseOptions("export", "IN.vtp -o OUT.fe [OPTIONS]", opts, argc, argv, vm, &positional))
  {
    return 0;
  }
  if (!vm.count("input"))
  {
    throw UsageError{ "no input network (foam export IN.vtp -o OUT.fe)" };
  }
  if (!vm.count("output"))
  {
    throw UsageError{ "the option '--output' (-o OUT.fe) is required" };
  }
  const std::string output = vm["output"].as<std::string>();
  if (!EndsWith(output, ".fe"))
  {
    throw UsageError{ "the output file must end in .fe (Surface Evolver; got '" + output + "')" };
  }
  const std::string model = vm["model"].as<std::string>();
  if (model != "quadratic" && model != "linear")
  {
    throw UsageError{ "unknown --model '" + model + "' (quadratic or linear)" };
  }
  Mesh mesh;
  std::string error;
  if (!ReadNetworkFile(vm["input"].as<std::string>(), mesh, &error) ||
    !WriteEvolverDatafile(mesh, output, &error, model == "quadratic"))
  {
    throw UsageError{ error };
  }
  if (!vm.count("quiet"))
  {
    std::cout << "wrote " << output << ": " << mesh.NumberOfCells() << " cells, "
              << mesh.NumberOfFilms() << " films\n";
  }
  return 0;
}

} // namespace app
} // namespace foam
