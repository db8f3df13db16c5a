# Filled in by the simulation module.
