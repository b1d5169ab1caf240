line:
  scaling: raw
  canny_low: 20
  canny_high: 60
  hough_votes_per_row: 0.25
  hough_rho_px: 1
  hough_theta_deg: 1
  border_tolerance_bins: 2
mask:
  half_width_bins: 2
  all_accepted_lines: true
ransac:
  distance_threshold_m: 0.03
  max_iterations: 200
  max_points: 5000
  y_filter_m: -0.5
cph:
  min_count: 3
