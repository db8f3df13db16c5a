# Calibration target(s), Kalibr target.yaml format (written by rigcal).
target_type: 'charuco'
squaresX: 9
squaresY: 7
squareLength: 0.04   # metres
markerLength: 0.03   # metres
dictionary: DICT_4X4_50
