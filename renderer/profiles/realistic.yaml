# The Phab 2 Pro's camera with every sourced ToF error source on (renderer/profiles/README.md,
# README "The simulated sensor"): the built-in `phab2pro` plus multipath interference, motion
# over the exposure, pose and gravity errors as Tango delivers them, and the ambient light of a
# daylit office. Every other field keeps the `phab2pro` value.
name: realistic
noise:
  multipath: true
  ambient_klux: 1.0      # a daylit office: ~1 klux of daylight through the windows (EN 12464-1
                         # asks 0.5 klux on the desk; window light adds the near infrared)
motion:
  enabled: true
pose:
  enabled: true
  latency_s: 0.03        # the newest pose lags the motion by the visual-inertial filter's delay
