# Tests of the pose module.
