# Tests of the calibration pipeline.
