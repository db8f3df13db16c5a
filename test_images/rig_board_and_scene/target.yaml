# Calibration target(s), Kalibr target.yaml format (written by rigcal).
target_type: 'aprilgrid'
tagCols: 6
tagRows: 6
tagSize: 0.07      # metres
tagSpacing: 0.3   # ratio of tagSize
