# What every node of the stack declares beside its own parameters (iauv_common.ros.stack_node).
/**:
  ros__parameters:
    # How the node answers ticks (docs/interfaces.md, "Stepping"): auto follows simulator/info (and
    # answers as in lockstep while a simulator of contract version 1 says nothing).
    stepping: auto
    # Realtime: a tick whose inputs are not all in this long after its joint_states is answered with the
    # newest inputs there are (a late command is a lost command on a free-running simulator). 6 ms of
    # the 10 ms period leave the command 4 ms to reach the simulator before its next step.
    answer_deadline: 0.006
    # At each tick, wait for one sample stamped within the tick's period (after the previous tick, at or
    # before this one) of each sensor the node uses at the tick rate: the IMU (navigation) and the
    # fingertip forces (gripper controller, sequencer). Messages of different topics may arrive in any
    # order, also those the simulator published before the tick; without this wait, whether a tick's
    # IMU sample was in before the tick was answered made two lockstep runs with one seed differ.
    # false for a world whose such sensors are slower than the ticks (a tick would wait for nothing).
    wait_for_sensors: true
    # Lockstep: a tick whose only missing inputs are such sensor samples this long after its joint_states
    # is answered with the newest samples there are, and the node says so. Sensor data is best effort and
    # a sample can be lost on its way (on a machine running two missions and a test suite, a tick-0
    # fingertip force never came, and the gripper waited until the simulator gave up on it after 10 s);
    # 0.5 s is far beyond any sample's transit and below the simulator's lockstep_timeout (1 s).
    sensor_patience: 0.5
    # Lockstep: a camera frame announced (camera_info) whose perception result has not come this long
    # after the joint_states of the tick that waits for it is taken as lost on its way to the pose
    # estimator (an image is best effort: the pose estimator stopped for 2 s never got the one sent
    # meanwhile, and the lockstep waited for its result until the simulator gave up). A pose estimate
    # takes a few ms; 2 s is the commands' liveliness lease (iauv_common.ros.qos), the longest stall the
    # simulator awaits without question.
    frame_patience: 2.0
