# Calibration target(s), Kalibr target.yaml format (written by rigcal).
target_type: 'checkerboard'
targetCols: 9
targetRows: 6
rowSpacingMeters: 0.04
colSpacingMeters: 0.04
