sfa_library(sfa_models models sfa_nn)
