<mujoco model="lumped_2stage">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.0001" integrator="RK4" gravity="0 0 0">
    <flag contact="disable" />
  </option>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" />
    <geom name="base" type="box" size="0.2 0.2 0.01" pos="-0.0 -0.125 -0.0" rgba="0.5 0.5 0.5 1" contype="0" conaffinity="0" />
    <body name="plate" pos="0.0 0.0 0.0">
      <inertial pos="0 0 0" mass="31.7" diaginertia="0.07937896751083637 0.07937896751083637 0.07937896751083637" />
      <joint name="plate_slide" type="slide" axis="0.0 1.0 0.0" stiffness="3378239.0" damping="10.0" springref="0" />
      <geom type="sphere" size="0.0791212420234946" mass="0" contype="0" conaffinity="0" rgba="0.2 0.4 0.8 1" />
      <site name="plate_site" size="0.01" />
      <body name="flywheel" pos="0.0 0.25 0.0">
        <inertial pos="0 0 0" mass="8.0" diaginertia="0.008000000000000002 0.008000000000000002 0.008000000000000002" />
        <joint name="flywheel_slide" type="slide" axis="0.0 1.0 0.0" stiffness="56321.0" damping="600.0" springref="0" />
        <geom type="sphere" size="0.05" mass="0" contype="0" conaffinity="0" rgba="0.2 0.4 0.8 1" />
        <site name="flywheel_site" size="0.01" />
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="drive" site="flywheel_site" gear="0.0 1.0 0.0 0.0 0.0 0.0" gainprm="1" biasprm="0 0 0" />
  </actuator>
  <sensor>
    <jointpos name="plate_slide_pos" joint="plate_slide" />
    <jointvel name="plate_slide_vel" joint="plate_slide" />
    <accelerometer name="plate_acc" site="plate_site" />
    <accelerometer name="flywheel_acc" site="flywheel_site" />
  </sensor>
</mujoco>
