# gyrod_core: readout sources are added here (target_sources(gyrod_core PRIVATE ...)).
