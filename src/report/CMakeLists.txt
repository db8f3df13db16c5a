# Filled in by the report module.
