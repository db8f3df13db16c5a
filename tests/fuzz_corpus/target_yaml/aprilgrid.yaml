# Calibration target(s), Kalibr target.yaml format (written by rigcal).
target_type: 'aprilgrid'
tagCols: 6
tagRows: 6
tagSize: 0.088      # metres
tagSpacing: 0.3   # ratio of tagSize
