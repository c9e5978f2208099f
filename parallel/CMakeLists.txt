# halewing::parallel: the PETSc + SLEPc modal backend under MPI and the MPI sweep distribution.
# Built only with HALEWING_WITH_PETSC (top-level CMakeLists.txt); PETSc stays out of its headers.
halewing_module(halewing_parallel PUBLIC halewing_modal halewing_fem
  PRIVATE PkgConfig::PETSC PkgConfig::SLEPC MPI::MPI_CXX)
target_compile_definitions(halewing_parallel PUBLIC HALEWING_WITH_PETSC=1)
