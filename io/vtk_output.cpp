#include "io/vtk_output.hpp"

#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "io/atomic_file.hpp"

namespace halewing::io {
namespace {

// VTK cell type and the Gmsh -> VTK node permutation (vtk[i] = gmsh[perm[i]]; as in meshio).
int vtk_type(fem::ElementType t, std::vector<int>& perm) {
  using T = fem::ElementType;
  perm.clear();
  switch (t) {
    case T::Tri3: return VTK_TRIANGLE;
    case T::Tri6: return VTK_QUADRATIC_TRIANGLE;
    case T::Quad4: return VTK_QUAD;
    case T::Quad8: return VTK_QUADRATIC_QUAD;
    case T::Hex8: return VTK_HEXAHEDRON;
    case T::Prism6: return VTK_WEDGE;
    case T::Tet10: perm = {0, 1, 2, 3, 4, 5, 6, 7, 9, 8}; return VTK_QUADRATIC_TETRA;
    case T::Hex20:
      perm = {0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15};
      return VTK_QUADRATIC_HEXAHEDRON;
    default: return -1;
  }
}

}  // namespace

void write_modes_vtk(const std::filesystem::path& dir, const fem::Model& model, const modal::ModalResult& result) {
  const fem::Mesh& mesh = model.mesh;
  const fem::DofSystem& ds = result.system.dofs;
  create_output_directories(dir / "modes");  // dir is a staged output

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const auto& x : mesh.nodes) points->InsertNextPoint(x.x(), x.y(), x.z());
  for (const auto& x : ds.reference_nodes) points->InsertNextPoint(x.x(), x.y(), x.z());

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  std::set<int> structural;
  for (const auto& s : model.sections)
    if (const auto* g = mesh.find_group(s.group))
      for (int e : g->elements) structural.insert(e);
  std::vector<int> perm;
  vtkNew<vtkIdList> ids;
  for (int e : structural) {
    const fem::Element& el = mesh.elements[e];
    const int type = vtk_type(el.type, perm);
    if (type < 0) continue;
    ids->Reset();
    for (size_t i = 0; i < el.nodes.size(); ++i) ids->InsertNextId(el.nodes[perm.empty() ? i : perm[i]]);
    grid->InsertNextCell(type, ids);
  }
  for (int r = 0; r < int(ds.reference_nodes.size()); ++r) {
    ids->Reset();
    ids->InsertNextId(ds.num_mesh_nodes + r);
    grid->InsertNextCell(VTK_VERTEX, ids);
  }

  const int nmodes = int(result.frequencies_hz.size());
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (int k = 0; k < nmodes; ++k) {
    vtkNew<vtkDoubleArray> disp, rot;
    disp->SetName("displacement");
    disp->SetNumberOfComponents(3);
    disp->SetNumberOfTuples(ds.num_nodes);
    rot->SetName("rotation");
    rot->SetNumberOfComponents(3);
    rot->SetNumberOfTuples(ds.num_nodes);
    for (int n = 0; n < ds.num_nodes; ++n)
      for (int d = 0; d < 3; ++d) {
        disp->SetComponent(n, d, result.shapes(6 * n + d, k));
        rot->SetComponent(n, d, result.shapes(6 * n + 3 + d, k));
      }
    grid->GetPointData()->Initialize();
    grid->GetPointData()->AddArray(disp);
    grid->GetPointData()->AddArray(rot);
    grid->GetPointData()->SetActiveVectors("displacement");
    vtkNew<vtkDoubleArray> freq;
    freq->SetName("frequency_hz");
    freq->InsertNextValue(result.frequencies_hz[k]);
    vtkNew<vtkFieldData> fd;
    fd->AddArray(freq);
    grid->SetFieldData(fd);

    char name[32];
    std::snprintf(name, sizeof name, "mode_%03d.vtu", k + 1);
    AtomicPath ap(dir / "modes" / name);
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(ap.temp().c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
    // zlib's fastest level: on the 291 600-DOF solid strip (10 modes, 27 MB written) the files take
    // 0.68 s instead of 1.15-1.46 s at VTK's default level 5, for 2.4 % more bytes.
    writer->SetCompressionLevel(1);
    if (writer->Write() != 1) throw std::runtime_error("VTK could not write " + (dir / "modes" / name).string());
    ap.commit();
    pvd << "    <DataSet timestep=\"" << (k + 1) << "\" group=\"\" part=\"0\" file=\"modes/" << name << "\"/>\n";
  }
  pvd << "  </Collection>\n</VTKFile>\n";
  write_text_atomic(dir / "modes.pvd", pvd.str());
}

}  // namespace halewing::io
