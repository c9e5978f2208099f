#pragma once
// Gmsh SDK adapter: read MSH 4.1 (ASCII or binary) files, or take the model currently held by the
// Gmsh SDK (used by the parametric wing builder), into a fem::Mesh with its physical groups.
#include <string>

#include "fem/mesh.hpp"

namespace halewing::meshes {

// Reads a mesh file with the Gmsh SDK. Throws InputError (file, rule broken) for a missing or
// unreadable file, an element type halewing does not support, or a mesh without physical groups.
fem::Mesh read_msh(const std::string& path);

// Converts the mesh of the current Gmsh model (gmsh::initialize() already called by the caller).
// Only elements that belong to a physical group are kept; nodes are renumbered densely.
fem::Mesh mesh_from_current_gmsh_model(const std::string& source_name);

// Writes any fem::Mesh (nodes, elements, physical groups) as Gmsh MSH 4.1 to exactly `path`, which
// must end in ".msh" (Gmsh picks the format from it). Not atomic by itself: a command's output goes
// through io::AtomicPath (app/cmd_mesh.cpp), which also registers it for the interrupt clean-up.
void write_mesh_msh(const fem::Mesh& mesh, const std::string& path);

// RAII guard for gmsh::initialize()/finalize(), quiet by default. Gmsh is process-global: use one at a time.
// gmsh::initialize sets the calling thread's OpenMP thread count to its General.NumThreads (1 by
// default), which would leave every later OpenMP region of the run (assembly, the eigensolver's
// block products) on one thread: the destructor restores the count found at construction.
class GmshSession {
 public:
  explicit GmshSession(bool verbose = false);
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  int omp_threads_ = 1;
};

}  // namespace halewing::meshes
