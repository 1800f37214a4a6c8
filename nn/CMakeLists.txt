sfa_library(sfa_nn nn sfa_core sfa_tensor HDF5::HDF5)
