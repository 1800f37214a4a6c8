sfa_library(sfa_nn nn sfa_tensor HDF5::HDF5)
