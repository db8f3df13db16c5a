target_type: 'circlegrid'
targetCols: 4
targetRows: 11
spacingMeters: 0.02
asymmetricGrid: True
circleDiameterMeters: 0.012
