# Kalibr AprilGrid 6x6 of tag36h11, as used by EuRoC (tags 88 mm, gaps 26.4 mm).
target_type: 'aprilgrid'
tagCols: 6
tagRows: 6
tagSize: 0.088
tagSpacing: 0.3
