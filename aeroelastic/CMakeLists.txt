# halewing::aeroelastic: Theodorsen, ONERA, slender body, typical section, Hodges-Dowell Galerkin
# model, linear flutter, nonlinear time marching. Depends on modal/ data types only, not on fem.
halewing_module(halewing_aeroelastic PUBLIC halewing_modal Eigen3::Eigen PRIVATE Ceres::ceres LAPACK::LAPACK)
