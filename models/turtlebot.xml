<!-- gnbench's Turtlebot-2-like robot, included by every scene inside its <worldbody>.
     Base: a capsule of radius 0.17 m (see server/sim/robot.h) whose straight part spans
     z = 0.18..0.22 m, so every
     obstacle (boxes from the floor, 0.8 m or 3 m high) touches it at the full radius: in plan the
     robot is a disc of radius 0.17 m and about 0.4 m tall. Planar joints x, y, yaw; the simulator
     sets their velocities from (v, w) in the robot frame. Depth camera: 0.45 m above the floor,
     0.08 m ahead of the centre, level, looking along +x of the base (fovy is set by the scene
     builder from the horizontal field of view). Group 3 keeps the robot out of its own images. -->
<mujoco>
  <body name="robot" pos="0 0 0">
    <joint name="robot_x" type="slide" axis="1 0 0" damping="0" armature="1"/>
    <joint name="robot_y" type="slide" axis="0 1 0" damping="0" armature="1"/>
    <joint name="robot_yaw" type="hinge" axis="0 0 1" damping="0" armature="1"/>
    <geom name="robot_base" type="capsule" fromto="0 0 0.18 0 0 0.22" size="0.17" group="3"
          contype="1" conaffinity="0" mass="6" rgba="0.2 0.2 0.2 1"/>
    <camera name="depth_camera" pos="0.08 0 0.45" xyaxes="0 -1 0 0 0 1" fovy="140"/>
  </body>
</mujoco>
