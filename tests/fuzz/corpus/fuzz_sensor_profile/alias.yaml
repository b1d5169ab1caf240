name: [a, b]
motion:
  &x {exposure_s: *x}
