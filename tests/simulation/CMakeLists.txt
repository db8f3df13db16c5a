# Tests of the simulation module.
