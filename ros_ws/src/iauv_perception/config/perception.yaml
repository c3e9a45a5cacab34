# Pose estimation (pose_estimation node) and grasp planning (grasp_planner node); schema
# iauv_perception.config. The object they know is iauv_common's config/object.yaml.
/**:
  ros__parameters:
    detector:
      hue_tolerance: 8            # OpenCV hue units: half the gap between the markers' hues (22)
      # A marker is a vivid disk: saturation 255 and value 235 when close, and still above 0.9 and 107
      # at 2 m in clear coastal water (the attenuated red, the darkest). The water itself is saturated
      # (0.8 for the simulator's [20, 70, 100]) but dark (value <= 100), and the sandy floor it tints is
      # pale (saturation below 0.7 out to 5 m; beyond, the far floor spans the image's border, which no
      # marker's blob may touch): at 120 and 60 both passed, and took a marker's hue over half the image.
      minimum_saturation: 180
      minimum_value: 105
      minimum_area: 4.0           # [px^2]
      minimum_markers: 4          # POSIT needs four non-coplanar points
      pixel_sigma_floor: 0.3      # [px] smallest image-point sigma for the pose covariance
    planner:
      # Surface discretisation (the paper: 1325 points for the cylinder, 1091 for the sphere)
      cylinder_around: 45
      cylinder_along: 25
      cylinder_cap_points: 100
      sphere_points: 1091
      # Virtual-force gains (eq 41) and stopping rule
      k_cm: 200.0                 # [N/m]
      k_a: 1.0                    # [N]
      k_e: 1.0                    # [N/rad]
      k_beta: 3.0                 # [N/rad]
      threshold: 0.05             # alpha [N]
      max_iterations: 500
      safety_distance: 0.01       # [m] kept from the surface during the iterations
      direction_cone: 0.7853981633974483   # [rad] a step may deviate 45 deg from the tangential force
      # Initial candidates, object frame [x, y, z] x 3: deliberately not equilateral (Figures 24-25)
      initial_candidates: [0.025, 0.0, 0.02, 0.0192, 0.0161, -0.01, -0.0234, -0.0088, 0.005]
