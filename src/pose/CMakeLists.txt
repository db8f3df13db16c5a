# Filled in by the pose module.
