# The Phab 2 Pro's camera with every sourced ToF error source on (renderer/profiles/README.md,
# docs/sensor.md): the built-in `phab2pro` plus multipath interference, motion
# over the exposure, pose and gravity errors as Tango delivers them, and the ambient light of an
# office with some daylight. Every other field keeps the `phab2pro` value.
name: realistic
noise:
  multipath: true
  ambient_klux: 0.1      # an office under artificial light (almost no near infrared) with some
                         # daylight from the windows: ~0.1 klux of sunlight's spectrum; a sunlit
                         # room (~10 klux) leaves the phone almost blind (docs/sensor.md)
motion:
  enabled: true
pose:
  enabled: true
  latency_s: 0.03        # the newest pose lags the motion by the visual-inertial filter's delay
