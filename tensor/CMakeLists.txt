sfa_library(sfa_tensor tensor Eigen3::Eigen OpenMP::OpenMP_CXX)
