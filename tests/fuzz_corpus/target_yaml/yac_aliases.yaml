target_type: 'aprilgrid'
tag_rows: 4
tag_cols: 5
tag_size: 0.05
tag_spacing: 0.25
tag_id_offset: 10
tagBorderBits: 1
id: 2
