case: refine=2
label: ''
params:
- - refine
  - 2.0
status: ok
message: ''
metrics:
- - peak1_mpa
  - 6.5013387854939575
- - peak1_time_s
  - 191.36352604624892
- - peak2_mpa
  - 6.537889224703798
- - peak2_time_s
  - 378.28396649128103
- - excess1_mpa
  - 0.5013387854939578
- - p_fail_mpa
  - 6.5013387854939575
- - p_fail_time_s
  - 191.36352604624892
- - excess_fail_mpa
  - 0.5013387854939578
- - p_prop_mpa
  - 6.537889224703798
- - p_prop_time_s
  - 378.28396649128103
- - p_inj_mpa_end
  - 0.9995525218541955
- - fracture_length_mm
  - 24.938204877256112
- - fracture_length_mm_at_1000s
  - 6.1878156485144284
- - p_inj_mpa_at_1000s
  - 6.384110438293178
- - fracture_length_mm_at_2000s
  - 9.312709729181947
- - p_inj_mpa_at_2000s
  - 6.3458272216502865
- - fracture_length_mm_at_4000s
  - 13.937640133824672
- - p_inj_mpa_at_4000s
  - 6.284357901045963
- - fracture_angle_deg
  - 0.2035590039217192
- - orientation
  - horizontal
- - boundary_reached_s
  - 4350.0
- - band_width_mm
  - 0.11653805934727042
- - mass_error_max_water
  - 2.3172611431599992e-7
- - steps
  - 186.0
- - rejected_steps
  - 20.0
- - wall_s
  - 3359.555405627
