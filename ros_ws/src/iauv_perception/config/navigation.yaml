# Navigation filter (navigation node; schema iauv_perception.config). The datum and the origin's depth
# describe the world the vehicle is in (for our simulator they must equal its sensors.gps.datum_* and
# scenario.initial_depth: tests/workspace/test_configuration_consistency.py checks the files, and a
# mission refuses a --config that makes them differ); the sensors' mounting positions come from
# robot_description; the sigmas are the paper's sensors (section "I-AUV model").
/**:
  ros__parameters:
    datum_latitude: 44.095        # [deg] latitude of the world origin
    datum_longitude: 9.86         # [deg]
    world_origin_depth: 5.0       # [m] depth of the world origin (the vehicle's initial CG)
    water_density: 1025.0         # [kg/m^3]
    gravity: 9.81                 # [m/s^2]
    atmospheric_pressure: 101325.0  # [Pa]
    imu_rate: 100.0               # [Hz]
    accel_noise: 5.886e-3         # [m/s^2] per sample: 60 ug/sqrt(Hz) at 100 Hz (Xsens MTi-630)
    gyro_noise: 1.2217e-3         # [rad/s] per sample: 0.007 deg/s/sqrt(Hz) at 100 Hz
    accel_bias_walk: 1.0e-4       # [m/s^2/sqrt(s)] allowed drift of the accelerometer bias
    gyro_bias_walk: 1.0e-5        # [rad/s/sqrt(s)]
    orientation_sigma: 0.0017453292519943296   # [rad] 0.1 deg (Xsens MTi)
    dvl_sigma: 0.001              # [m/s] 0.1 cm/s (Teledyne Explorer)
    depth_sigma: 0.3              # [m] (STS DTM)
    gps_sigma: 1.2                # [m] (Adafruit GPS)
    initial_position_sigma: 0.05  # [m]: the vehicle starts at the world origin (its definition)
    initial_velocity_sigma: 0.05  # [m/s]: at rest
    reopen_after: 5               # the 5th gate failure in a row of one sensor is fused anyway (an
                                  # overconfident filter, not an outlier): 0.5 s of DVL, 50 ms of IMU
