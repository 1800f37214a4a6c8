# sfa_train: dataset batching/augmentation, the three trainers, the run log/plots and `sfa train`.
# It reads datasets through datagen's schema library only (no simulator, renderer or PCL).
find_package(Threads REQUIRED)
sfa_library(sfa_train train sfa_core sfa_models sfa_datagen_dataset yaml-cpp CLI11::CLI11 Threads::Threads)
