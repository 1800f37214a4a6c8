# sfa_models: the SfA networks (hold/push Point Transformers, aggregation/joint 3D U-Nets), their model configs
# (YAML via yaml-cpp) and input helpers.
sfa_library(sfa_models models sfa_nn yaml-cpp)
