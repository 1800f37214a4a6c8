sfa_library(sfa_infer infer sfa_models sfa_datagen)
