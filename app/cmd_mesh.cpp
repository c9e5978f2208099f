// halewing mesh MODEL.toml --out FILE.msh: the Gmsh MSH 4.1 mesh of a parametric wing model.
#include <iostream>

#include "app/command.hpp"
#include "io/atomic_file.hpp"
#include "io/toml_util.hpp"
#include "io/wing_hook.hpp"
#include "meshes/wing_builder.hpp"

namespace {
struct MeshArgs {
  std::string model, out;
};

int run_mesh(const MeshArgs& a) {
  using namespace halewing;
  toml::table root = io::parse_toml_file(a.model);
  if (!root.contains("wing"))
    throw InputError(a.model, 0, "`halewing mesh` builds parametric wings: the model has no [wing] table");
  const meshes::WingParams p = io::read_wing(root, a.model);
  // Staged like every result (a registered temporary, renamed when complete): an interrupt or an
  // error leaves an earlier FILE.msh as it was and no temporary. Made before the meshing, so that a
  // bad --out (a directory) is reported at once.
  io::AtomicPath out(a.out, ".msh");
  const fem::Model model = meshes::build_wing_model(p, a.model);
  meshes::write_mesh_msh(model.mesh, out.temp().string());
  out.commit();
  std::cout << "wrote " << a.out << "\n";
  return 0;
}

halewing::app::CommandRegistrar reg("mesh", [](CLI::App& parent) {
  auto args = std::make_shared<MeshArgs>();
  auto* cmd = parent.add_subcommand("mesh", "the Gmsh mesh (MSH 4.1) of a parametric wing model");
  cmd->add_option("model", args->model, "MODEL.toml with a [wing] table")->required();
  cmd->add_option("--out", args->out, "output .msh file")->required();
  cmd->callback([args] { halewing::app::set_exit_code(run_mesh(*args)); });
});
}  // namespace
