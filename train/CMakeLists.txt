sfa_library(sfa_train train sfa_models sfa_datagen)
