cmake_minimum_required(VERSION 3.22)
project(halewing VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HALEWING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(HALEWING_SANITIZE)
  # No recovery: a UBSan finding must fail the test that hits it, not only print (scripts/sanitize).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  # Eigen switches to its own aligned allocator when __SANITIZE_ADDRESS__ is defined, but the
  # uninstrumented libgmsh keeps glibc malloc behind the same (interposed) Eigen template symbols:
  # a block allocated by one is freed by the other (bad free in getElementProperties for a pyramid).
  # ASan's malloc is 16-byte aligned on x86-64, all Eigen needs without AVX, so keep plain malloc.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
option(HALEWING_FUZZ "Build the libFuzzer targets of fuzz/ (clang++; instruments the whole tree)" OFF)
if(HALEWING_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Spectra REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(GTest REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOTCXX REQUIRED IMPORTED_TARGET plplot-c++)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)  # the C API (plFree2dGrid of the contour plots)
# Ceres's dependency search (FindBLAS through its FindSuiteSparse) would pick ATLAS's libf77blas +
# libatlas, which libceres-dev pulls in, ahead of the generic libblas: only the generic one, i.e. the
# system's libblas.so.3 alternative (see below).
set(BLA_VENDOR Generic)
find_package(Ceres REQUIRED)    # bounded nonlinear least squares (updating, identification)
# Ceres's exported target also lists ATLAS's libf77blas/libatlas itself (after the generic libblas).
# Linked in, they were as direct dependencies of every executable, ahead of libblas.so.3 in the dynamic
# linker's search order, so CHOLMOD's (and MUMPS's) dgemm_/dsyrk_/dtrsm_ bound to Debian's
# single-threaded generic ATLAS instead of the libblas.so.3 alternative (OpenBLAS from scripts/deps):
# the factorization of the L wing took 26.9 s instead of 13.7 s. The generic libblas.so stays.
# `halewing --version` prints which library dgemm_ comes from; tests/app/test_blas_binding.cpp checks it.
get_target_property(_ceres_links Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER _ceres_links EXCLUDE REGEX "lib(f77blas|atlas)\\.so")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${_ceres_links}")
find_package(NLopt REQUIRED)    # constrained design optimisation
# LAPACK (dgetrf/dgetrs of the harmonic-balance continuation, aeroelastic/dense_lu.hpp): the
# liblapack.so.3 it links by SONAME is the system's alternative at run time (OpenBLAS's; the
# link-time liblapack.so may point to ATLAS, whose SONAME is the same).
find_package(LAPACK REQUIRED)
find_library(GMSH_LIB gmsh REQUIRED)
find_path(GMSH_INC gmsh.h REQUIRED)
find_library(CHOLMOD_LIB cholmod REQUIRED)
# SuiteSparse_config (the allocator hooks the eigensolver sets for huge pages) lives in its own library.
find_library(SUITESPARSECONFIG_LIB suitesparseconfig REQUIRED)
find_path(CHOLMOD_INC cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
# Optional PETSc + SLEPc + MPI modal backend (parallel/, docs/parallel.md): on by default when
# pkg-config finds both packages; without them the build and every other test stay as they are.
pkg_check_modules(PETSC IMPORTED_TARGET PETSc)
pkg_check_modules(SLEPC IMPORTED_TARGET SLEPc)
find_package(MPI COMPONENTS CXX)
if(PETSC_FOUND AND SLEPC_FOUND AND MPI_CXX_FOUND)
  set(HALEWING_PETSC_DEFAULT ON)
else()
  set(HALEWING_PETSC_DEFAULT OFF)
endif()
option(HALEWING_WITH_PETSC "Build the PETSc/SLEPc MPI modal backend (parallel/)" ${HALEWING_PETSC_DEFAULT})
if(HALEWING_WITH_PETSC AND NOT HALEWING_PETSC_DEFAULT)
  message(FATAL_ERROR "HALEWING_WITH_PETSC=ON but PETSc, SLEPc or MPI was not found (scripts/deps installs them)")
elseif(NOT HALEWING_WITH_PETSC)
  message(STATUS "halewing: building without the PETSc backend (PETSc/SLEPc/MPI not found or HALEWING_WITH_PETSC=OFF)")
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(HalewingModule)

# Every module globs its own sources so that a new file needs no edit here.
add_subdirectory(fem)
add_subdirectory(modal)
add_subdirectory(aeroelastic)
add_subdirectory(calibration)
add_subdirectory(meshes)
add_subdirectory(io)
if(HALEWING_WITH_PETSC)
  add_subdirectory(parallel)
endif()
add_subdirectory(app)
if(HALEWING_WITH_PETSC)
  # --backend petsc and MPI sweeps; halewing_parallel carries HALEWING_WITH_PETSC=1 to the command.
  target_link_libraries(halewing PRIVATE halewing_parallel)
endif()

enable_testing()
include(GoogleTest)
add_subdirectory(tests)
if(HALEWING_FUZZ)
  add_subdirectory(fuzz)  # after enable_testing(): it adds the short fuzz runs to ctest
endif()
