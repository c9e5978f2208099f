# halewing::meshes: the Gmsh SDK adapter (MSH reading, parametric wing geometry and meshing).
halewing_module(halewing_meshes PUBLIC halewing_fem PRIVATE ${GMSH_LIB} OpenMP::OpenMP_CXX INCLUDES ${GMSH_INC})
