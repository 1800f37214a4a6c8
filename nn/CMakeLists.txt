# sfa_nn: layers, losses, optimisers and their kernels (OpenMP); checkpoints through core/h5_file (HDF5).
sfa_library(sfa_nn nn sfa_core sfa_tensor HDF5::HDF5 OpenMP::OpenMP_CXX)
