// Gmsh SDK adapter: MSH files and the current Gmsh model into fem::Mesh.
#include "meshes/gmsh_io.hpp"

#include <gmsh.h>
#include <omp.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "fem/errors.hpp"
#include "meshes/gmsh_types.hpp"

namespace halewing::meshes {
namespace {

std::string gmsh_type_name(int gmsh_type) {
  std::string name;
  int dim, order, nnodes, nprim;
  std::vector<double> local;
  try {
    gmsh::model::mesh::getElementProperties(gmsh_type, name, dim, order, nnodes, local, nprim);
  } catch (...) {
    name = "unknown";
  }
  return name + " (Gmsh type " + std::to_string(gmsh_type) + ")";
}

std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

// "$MeshFormat\n4.1 1 8": the file-type field is 1 for binary files.
bool is_binary_msh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string tag, version;
  int file_type = 0;
  in >> tag >> version >> file_type;
  return in && tag == "$MeshFormat" && file_type == 1;
}

// Gmsh's binary MSH reader can crash on a damaged file (found by fuzzing). Read binary files once in
// a child process first: if the child does not come back cleanly, the file is refused instead of
// taking the whole run down.
bool loads_in_child(const std::string& path) {
  const pid_t pid = fork();
  if (pid < 0) return true;  // cannot probe: read directly
  if (pid == 0) {
    // The probe has no clean-up thread (fork copies one thread) and must not write into the parent's
    // signal pipe: interrupts end the child by their default action.
    sigset_t set;
    sigemptyset(&set);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler != SIG_IGN) signal(sig, SIG_DFL);
      sigaddset(&set, sig);
    }
    sigprocmask(SIG_UNBLOCK, &set, nullptr);
    try {
      gmsh::initialize(0, nullptr, false);
      gmsh::option::setNumber("General.Terminal", 0);
      gmsh::open(path);
      std::vector<std::size_t> tags;
      std::vector<double> c, p;
      gmsh::model::mesh::getNodes(tags, c, p, -1, -1, true, false);
      gmsh::vectorpair groups;
      gmsh::model::getPhysicalGroups(groups);
      for (auto [d, t] : groups) {
        std::vector<int> ents;
        gmsh::model::getEntitiesForPhysicalGroup(d, t, ents);
        for (int e : ents) {
          std::vector<int> types;
          std::vector<std::vector<std::size_t>> et, en;
          gmsh::model::mesh::getElements(types, et, en, d, e);
        }
      }
    } catch (...) {
      _exit(1);
    }
    _exit(0);
  }
  // A signal (a profiler's or libFuzzer's timer) interrupts waitpid with EINTR: wait again, or the
  // child would be left a zombie and the damaged file read in this process after all.
  // A damaged file can also send Gmsh's reader into an endless loop (one fuzzed file did, in
  // GModel::setPhysicalName): a child that has not finished after kProbeSeconds is killed and the
  // file refused. Reading even a multi-million-node binary mesh takes seconds.
  constexpr double kProbeSeconds = 300;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kProbeSeconds);
  int status = 0;
  pid_t w;
  for (;;) {
    w = waitpid(pid, &status, WNOHANG);
    if (w == pid || (w < 0 && errno != EINTR)) break;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      do {
        w = waitpid(pid, &status, 0);
      } while (w < 0 && errno == EINTR);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (w < 0) return true;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

GmshSession::GmshSession(bool verbose) : omp_threads_(omp_get_max_threads()) {
  gmsh_mutex().lock();
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", verbose ? 1 : 0);
  gmsh::option::setNumber("General.Verbosity", verbose ? 5 : 1);
}

GmshSession::~GmshSession() {
  try {
    gmsh::finalize();
  } catch (...) {
  }
  omp_set_num_threads(omp_threads_);  // Gmsh's meshing inside the session keeps its own setting
  gmsh_mutex().unlock();
}

fem::Mesh mesh_from_current_gmsh_model(const std::string& source_name) {
  fem::Mesh mesh;
  mesh.source = source_name;

  std::vector<std::size_t> node_tags;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(node_tags, coords, params, -1, -1, true, false);
  std::unordered_map<std::size_t, int> gmsh_node_to_coord;  // tag -> position in coords
  gmsh_node_to_coord.reserve(node_tags.size());
  for (size_t i = 0; i < node_tags.size(); ++i) gmsh_node_to_coord[node_tags[i]] = int(i);

  std::unordered_map<std::size_t, int> node_index;  // gmsh tag -> dense index
  auto dense_node = [&](std::size_t tag) {
    auto it = node_index.find(tag);
    if (it != node_index.end()) return it->second;
    auto c = gmsh_node_to_coord.find(tag);
    if (c == gmsh_node_to_coord.end())
      throw InputError(source_name, 0, "element refers to node " + std::to_string(tag) + " which is not defined");
    int idx = int(mesh.nodes.size());
    mesh.nodes.emplace_back(coords[3 * c->second], coords[3 * c->second + 1], coords[3 * c->second + 2]);
    mesh.node_tags.push_back(long(tag));
    node_index.emplace(tag, idx);
    return idx;
  };

  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  if (groups.empty())
    throw InputError(source_name, 0, "the mesh has no physical groups; name the parts with physical groups");

  std::unordered_map<std::size_t, int> element_index;  // gmsh element tag -> index
  for (auto [gdim, gtag] : groups) {
    fem::PhysicalGroup group;
    group.dim = gdim;
    group.tag = gtag;
    gmsh::model::getPhysicalName(gdim, gtag, group.name);
    if (group.name.empty()) group.name = std::to_string(gtag);
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(gdim, gtag, entities);
    std::vector<int> group_nodes;
    for (int ent : entities) {
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> etags, enodes;
      gmsh::model::mesh::getElements(types, etags, enodes, gdim, ent);
      for (size_t t = 0; t < types.size(); ++t) {
        const std::optional<fem::ElementType> known = halewing_type(types[t]);
        if (!known)
          throw InputError(source_name, 0,
                           "unsupported element type " + gmsh_type_name(types[t]) + " in physical group '" +
                               group.name + "'; supported: quad4, quad8, tri3, tri6, hex8, hex20, tet10, prism6");
        const fem::ElementType type = *known;
        const int nn = fem::num_nodes(type);
        for (size_t e = 0; e < etags[t].size(); ++e) {
          auto found = element_index.find(etags[t][e]);
          int idx;
          if (found != element_index.end()) {
            idx = found->second;
          } else {
            fem::Element el;
            el.type = type;
            el.nodes.resize(nn);
            for (int a = 0; a < nn; ++a) el.nodes[a] = dense_node(enodes[t][e * nn + a]);
            idx = int(mesh.elements.size());
            mesh.elements.push_back(std::move(el));
            element_index.emplace(etags[t][e], idx);
          }
          group.elements.push_back(idx);
          for (int n : mesh.elements[idx].nodes) group_nodes.push_back(n);
        }
      }
      if (gdim == 0) {  // a point entity: its node even without a point element
        std::vector<std::size_t> ntags;
        std::vector<double> c, p;
        gmsh::model::mesh::getNodes(ntags, c, p, 0, ent, false, false);
        for (auto tag : ntags) group_nodes.push_back(dense_node(tag));
      }
    }
    std::sort(group_nodes.begin(), group_nodes.end());
    group_nodes.erase(std::unique(group_nodes.begin(), group_nodes.end()), group_nodes.end());
    group.nodes = std::move(group_nodes);
    mesh.groups.push_back(std::move(group));
  }
  return mesh;
}

fem::Mesh read_msh(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, 0, "mesh file does not exist");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "mesh path is not a regular file");
  bool loads = true;
  if (is_binary_msh(path)) {
    std::lock_guard<std::mutex> lock(gmsh_mutex());  // no other thread inside Gmsh while we fork
    loads = loads_in_child(path);
  }
  if (!loads)
    throw InputError(path, 0, "the binary MSH file is damaged: Gmsh cannot read it (save it again, or as ASCII)");
  GmshSession session;
  try {
    gmsh::open(path);
  } catch (const std::exception& e) {
    throw InputError(path, 0, std::string("cannot read mesh: ") + e.what());
  } catch (...) {
    throw InputError(path, 0, "cannot read mesh");
  }
  std::string last_error;
  try {
    gmsh::logger::getLastError(last_error);
  } catch (...) {
  }
  fem::Mesh mesh;
  try {
    mesh = mesh_from_current_gmsh_model(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, 0, std::string("cannot read mesh: ") + e.what());
  }
  if (mesh.elements.empty())
    throw InputError(
        path, 0,
        last_error.empty() ? "the mesh has no elements in any physical group" : "cannot read mesh: " + last_error);
  return mesh;
}

void write_mesh_msh(const fem::Mesh& mesh, const std::string& path) {
  namespace fs = std::filesystem;
  {
    GmshSession session;
    gmsh::model::add("hale-wing");
    // One discrete entity per set of groups an element belongs to (MSH 4 attaches groups to entities).
    std::vector<std::vector<int>> member(mesh.elements.size());
    for (size_t g = 0; g < mesh.groups.size(); ++g)
      for (int e : mesh.groups[g].elements) member[e].push_back(int(g));
    std::map<std::pair<int, std::vector<int>>, int> entity;
    std::map<int, std::map<int, std::pair<std::vector<std::size_t>, std::vector<std::size_t>>>> content;
    int max_dim = 0, node_entity = 0;
    for (size_t e = 0; e < mesh.elements.size(); ++e) {
      if (member[e].empty()) continue;
      const int dim = fem::dimension(mesh.elements[e].type);
      auto key = std::make_pair(dim, member[e]);
      auto it = entity.find(key);
      if (it == entity.end()) {
        it = entity.emplace(key, gmsh::model::addDiscreteEntity(dim)).first;
        if (dim >= max_dim) max_dim = dim, node_entity = it->second;
      }
      auto& c = content[it->second][gmsh_code(mesh.elements[e].type)];
      c.first.push_back(e + 1);
      for (int n : mesh.elements[e].nodes) c.second.push_back(std::size_t(n + 1));
    }
    std::vector<std::size_t> tags(mesh.nodes.size());
    std::vector<double> xyz;
    for (size_t n = 0; n < mesh.nodes.size(); ++n) {
      tags[n] = n + 1;
      for (int k = 0; k < 3; ++k) xyz.push_back(mesh.nodes[n][k]);
    }
    gmsh::model::mesh::addNodes(max_dim, node_entity, tags, xyz);
    for (auto& [ent, bytype] : content)
      for (auto& [type, c] : bytype) gmsh::model::mesh::addElementsByType(ent, type, c.first, c.second);
    for (size_t g = 0; g < mesh.groups.size(); ++g) {
      std::vector<int> ents;
      for (auto& [key, ent] : entity)
        if (std::find(key.second.begin(), key.second.end(), int(g)) != key.second.end()) ents.push_back(ent);
      if (ents.empty()) continue;
      const int tag = gmsh::model::addPhysicalGroup(mesh.groups[g].dim, ents);
      gmsh::model::setPhysicalName(mesh.groups[g].dim, tag, mesh.groups[g].name);
    }
    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::option::setNumber("Mesh.Binary", 0);
    try {
      gmsh::write(path);
    } catch (const std::exception& e) {
      std::error_code ec;
      fs::remove(path, ec);
      throw InputError(path, 0, std::string("cannot write mesh: ") + e.what());
    }
  }
}

}  // namespace halewing::meshes
