# gyrod_core: north sources are added here (target_sources(gyrod_core PRIVATE ...)).
