name: tiny
intrinsics: {width_px: 8, height_px: 6, fx_px: 5, fy_px: 5, cx_px: 4, cy_px: 3}
min_range_m: 0.1
max_range_m: 7
