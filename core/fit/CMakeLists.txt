# gyrod_core: fit sources are added here (target_sources(gyrod_core PRIVATE ...)).
