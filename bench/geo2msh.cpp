// Stand-in for the gmsh CLI where only the Gmsh SDK (libgmsh) is installed: meshes a .geo file.
//   g++ -O1 -o geo2msh bench/geo2msh.cpp -lgmsh
//   geo2msh FILE.geo DIM ORDER OUT.msh [-setnumber NAME VALUE]...
// The -setnumber options go to gmsh::initialize, which parses them as the gmsh CLI does (they
// define the .geo parser's variables before the file is read). ccx_bench.py builds and uses it
// when `gmsh` is not on PATH.
#include <gmsh.h>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: geo2msh FILE.geo DIM ORDER OUT.msh [-setnumber NAME VALUE]...\n";
    return 2;
  }
  std::vector<char*> args = {argv[0]};
  for (int k = 5; k < argc; ++k) args.push_back(argv[k]);
  gmsh::initialize(int(args.size()), args.data(), false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::open(argv[1]);
  gmsh::model::mesh::generate(std::atoi(argv[2]));
  gmsh::model::mesh::setOrder(std::atoi(argv[3]));
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::write(argv[4]);
  gmsh::finalize();
  return 0;
}
