# Calibration target(s), Kalibr target.yaml format (written by rigcal).
targets:
  - id: 0
    target_type: 'aprilgrid'
    tagCols: 6
    tagRows: 6
    tagSize: 0.08      # metres
    tagSpacing: 0.3   # ratio of tagSize
    tagIdOffset: 0
  - id: 1
    target_type: 'aprilgrid'
    tagCols: 6
    tagRows: 6
    tagSize: 0.08      # metres
    tagSpacing: 0.3   # ratio of tagSize
    tagIdOffset: 36
  - id: 2
    target_type: 'aprilgrid'
    tagCols: 6
    tagRows: 6
    tagSize: 0.08      # metres
    tagSpacing: 0.3   # ratio of tagSize
    tagIdOffset: 72
