# The object to grasp and its visual markers (ROS 2 parameter file): one home for the simulator, which
# builds it, and for perception, which knows it (the pose estimation's marker layout, the grasp
# planner's shape). Schema: iauv_common.object_model.
/**:
  ros__parameters:
    object:
      shape: cylinder
      radius: 0.025      # Table 8
      length: 0.06       # Table 8
      density: 7860.0    # Table 8 (steel)
      mass: 0.926        # Table 8; = density pi r^2 L = 0.9260 kg, checked when the model loads
      # Markers: coloured disks at known points of the object frame (origin at the centre of mass, z along
      # the axis). Four on the top base (coplanar) and four on the lateral surface near the top, so that
      # any view from above shows at least four non-coplanar markers (POSIT needs four). Identities are
      # the marker names; each has its own hue (OpenCV scale 0-179) so that detection knows which is which.
      markers:
        names: [top_0, top_90, top_180, top_270, side_45, side_135, side_225, side_315]
        # [x, y, z] triples [m], object frame
        positions: [0.014, 0.0, 0.03,
                    0.0, 0.014, 0.03,
                    -0.014, 0.0, 0.03,
                    0.0, -0.014, 0.03,
                    0.0176777, 0.0176777, 0.016,
                    -0.0176777, 0.0176777, 0.016,
                    -0.0176777, -0.0176777, 0.016,
                    0.0176777, -0.0176777, 0.016]
        # outward surface normal at each marker
        normals: [0.0, 0.0, 1.0,
                  0.0, 0.0, 1.0,
                  0.0, 0.0, 1.0,
                  0.0, 0.0, 1.0,
                  0.7071068, 0.7071068, 0.0,
                  -0.7071068, 0.7071068, 0.0,
                  -0.7071068, -0.7071068, 0.0,
                  0.7071068, -0.7071068, 0.0]
        hues: [0, 22, 45, 67, 90, 112, 135, 157]
        radius: 0.005    # [m] disk radius
