intrinsics:
  width_px: 224
  fx_px: 1e-300
  k1: 1e300
hough_k: 1e308
noise: {dropout: maybe, ambient_klux: -1}
