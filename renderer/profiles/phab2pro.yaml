# The Lenovo Phab 2 Pro depth camera: the values of the built-in profile "phab2pro"
# (renderer/sensor_profile.h), written out so a new camera can start from a copy of this file.
# Every field is optional; an omitted field keeps the value shown here. The sources of the
# defaults are in renderer/sensor_profile.h and docs/sensor.md.
name: phab2pro
intrinsics:             # core/intrinsics.h: pinhole with Brown distortion (Eq. 4.1-4.3)
  width_px: 224
  height_px: 172
  fx_px: 216.026
  fy_px: 216.026
  cx_px: 111.951
  cy_px: 85.5796
  k1: -0.155455
  k2: -1.28213
  p1: 8.59888e-4
  p2: 0.00116285
  k3: 2.74844
min_range_m: 0.2        # saturation below 0.2 m (§4.4.1)
max_range_m: 4.0        # nothing comes back from beyond this
hough_k: 0.157727       # Eq. 3.1 slope, fitted by `vwc calibrate` (§3.1; thesis: 0.1478)
hough_d_deg: 163.2587   # Eq. 3.1 offset, deg, fitted likewise (thesis: 163.223)
noise:                  # renderer/tof_model.h
  axial_noise: true
  read_noise: true
  dropout: true
  flying_pixels: true
  mixed_pixels: true
  multipath: false      # on in realistic.yaml
  saturation: true
  phase_wrapping: true
  ambient_light: true
  range_limits: true
  specular_holes: true
  sigma_floor_m: 0.0003
  sigma_ref_m: 0.0018
  sigma_ref_amplitude: 0.5
  read_noise_amplitude: 0.02
  ambient_klux: 0.0
  ambient_amplitude_per_klux: 0.5
  saturation_amplitude: 40.0
  modulation_frequency_hz: 80.32e6
  unambiguous_range_m: 7.46
  dropout_amplitude: 0.05    # calibrated: office_clutter, corridor return 30-45 % (Tables 5.1, 5.2)
  dropout_softness: 0.5
  flying_threshold_m: 0.15
  flying_probability: 0.5
  confidence_amplitude: 0.05
  illumination_falloff: 4.0
  multipath_block_px: 12
motion:                 # the raw phase images taken while the phone moves
  enabled: false        # on in realistic.yaml
  exposure_s: 0.02
pose:                   # pose and gravity as Tango delivers them
  enabled: false        # on in realistic.yaml
  gravity_noise_deg: 0.1
  gravity_bias_deg: 0.5
  gravity_bias_time_s: 5.0
  heading_noise_deg: 0.2
  heading_bias_deg: 2.0
  heading_bias_time_s: 30.0
  latency_s: 0.0
