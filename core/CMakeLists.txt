# sfa_core: what every layer shares (SPEC §1): seeded RNG and seed derivation, errors, text files, progress lines.
sfa_library(sfa_core core)
add_dependencies(sfa_core check_layering)
