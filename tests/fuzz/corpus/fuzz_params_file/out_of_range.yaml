line: {canny_low: 200, canny_high: 100, window_deg: 2}
ransac: {max_iterations: 1e9, y_filter_m: nan}
