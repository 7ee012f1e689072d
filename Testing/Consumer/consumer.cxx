// Generates a small foam through the installed FoamVTK libraries and reads it back.
#include <FoamGenerators.h>
#include <FoamNetworkFile.h>
#include <FoamValidate.h>

#include <iostream>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: consumer FILE.vtp\n";
    return 2;
  }
  foam::GeneratorOptions o;
  o.cells = 50;
  foam::Mesh m, back;
  std::string err;
  if (!foam::GenerateNetwork(o, m, &err) || !foam::WriteNetworkFile(m, argv[1], &err) ||
    !foam::ReadNetworkFile(argv[1], back, &err) || !foam::SameNetwork(m, back, &err))
  {
    std::cerr << "consumer: " << err << "\n";
    return 1;
  }
  std::cout << "consumer: " << back.NumberOfCells() << " cells, " << foam::Validate(back).Summary()
            << "\n";
  return 0;
}
