# sfa_models: the SfA networks (hold/push Point Transformers, aggregation/joint 3D U-Nets), their model configs
# (YAML via yaml-cpp), input helpers and `sfa weights check` (CLI11).
sfa_library(sfa_models models sfa_nn yaml-cpp CLI11::CLI11)
