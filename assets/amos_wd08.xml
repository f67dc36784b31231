<mujoco model="AMOS-WD08">
  <!-- AMOS-WD08 eight-legged walking machine (Manoonpong et al., Sect. 2). See README.md. -->
  <!--
    Conventions (docs/contract.md; numbers and sources in README.md):
    - world/trunk: x forward, y left, z up. Units: m, kg, rad, N, N m.
    - each leg is built in its own frame: x outward from the body, z up.
    - TC (thoraco-coxal): vertical axis, + swings the leg forward on both sides (axis +z right, -z left);
      zero = leg perpendicular to the body axis.
    - CTr (coxa-trochanteral): + elevates the leg; zero = femur horizontal.
    - FTi (femur-tibia): + extends the tibia (foot outward); zero = tibia at a right angle to the femur.
    - position servos named like their joints: ctrl = joint target (rad); torque clipped at the stall
      torque (forcerange); the joint damping gives the no-load speed tau_max / damping.
    - visual geoms: group 2, no collisions; collision geoms: group 3 (capsules, boxes, spheres).
  -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <default>
    <default class="wd08">
      <joint damping="0.2" armature="0.0015"/>
      <position kp="4.0" forcerange="-0.8 0.8" inheritrange="1"/>
      <site group="4" rgba="0.9 0.2 0.2 1"/>
      <default class="TC_R">
        <joint axis="0 0 1" range="-1.0472 1.0472"/>
      </default>
      <default class="TC_L">
        <joint axis="0 0 -1" range="-1.0472 1.0472"/>
      </default>
      <default class="CTr">
        <joint axis="0 -1 0" range="-1.309 1.309"/>
      </default>
      <default class="FTi">
        <joint axis="0 -1 0" range="-0.69813 1.2217"/>
      </default>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0" material="frame"/>
        <default class="body_visual">
          <geom type="box" material="shell"/>
        </default>
        <default class="coxa_visual">
          <geom type="box" material="servo"/>
        </default>
        <default class="servo_visual">
          <geom type="box" material="servo"/>
        </default>
        <default class="femur_visual">
          <geom type="box" material="frame"/>
        </default>
        <default class="tibia_visual">
          <geom type="capsule" size="0.005" material="frame"/>
        </default>
        <default class="spring_visual">
          <geom type="capsule" size="0.0035" material="spring"/>
        </default>
        <default class="foot_visual">
          <geom type="sphere" size="0.006" material="rubber"/>
        </default>
      </default>
      <default class="collision">
        <geom group="3" density="0" rgba="0.3 0.6 0.9 0.4" friction="0.8 0.02 0.001"/>
        <default class="coxa">
          <geom type="capsule" size="0.009"/>
        </default>
        <default class="femur">
          <geom type="capsule" size="0.0075"/>
        </default>
        <default class="tibia">
          <geom type="capsule" size="0.005"/>
        </default>
        <default class="foot">
          <geom type="sphere" size="0.006" friction="1.0 0.02 0.001" priority="1"
                solref="0.03 1" solimp="0.95 0.99 0.001"/>
        </default>
      </default>
      <default class="foot_site">
        <site type="sphere" size="0.008" rgba="0.2 0.9 0.2 0.3"/>
      </default>
      <default class="ir">
        <site type="box" size="0.004 0.007 0.003" group="2" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="shell" rgba="0.85 0.55 0.15 1"/>
    <material name="frame" rgba="0.75 0.75 0.78 1" specular="0.5" shininess="0.5"/>
    <material name="servo" rgba="0.12 0.12 0.14 1"/>
    <material name="spring" rgba="0.6 0.6 0.2 1"/>
    <material name="rubber" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <worldbody>
    <body name="trunk" pos="0 0 0.08" childclass="wd08">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="1.82" diaginertia="0.0012133 0.013893 0.014621"/>
      <geom class="body_visual" pos="0 0 0" size="0.13 0.035 0.02"/>
      <geom name="trunk" class="collision" type="box" pos="0 0 0" size="0.13 0.035 0.02"/>
      <geom class="body_visual" pos="0 0 0" size="0.08 0.042 0.018"/>
      <geom name="trunk_mid" class="collision" type="box" pos="0 0 0" size="0.08 0.042 0.018"/>
      <geom class="body_visual" pos="0.152 0 0" size="0.023 0.026 0.016"/>
      <geom name="head" class="collision" type="box" pos="0.152 0 0" size="0.023 0.026 0.016"/>
      <geom class="body_visual" pos="-0.152 0 0" size="0.023 0.022 0.016"/>
      <geom name="rear" class="collision" type="box" pos="-0.152 0 0" size="0.023 0.022 0.016"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <site name="IR_FR" class="ir" pos="0.177 -0.018 0" zaxis="0.96593 -0.25882 0"/>
      <site name="IR_FL" class="ir" pos="0.177 0.018 0" zaxis="0.96593 0.25882 0"/>
      <site name="IR_RP" class="ir" pos="-0.177 0 0" zaxis="-1 0 0"/>
      <!-- R1: right front leg -->
      <body name="R1_coxa" pos="0.115 -0.035 0" xyaxes="0 -1 0 1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="R1_TC" class="TC_R"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="R1_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="R1_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="R1_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="R1_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="R1_foot" class="foot" pos="0 0 -0.07"/>
            <site name="R1_foot" class="foot_site" pos="0 0 -0.07"/>
            <site name="IR_R1" class="ir" pos="0.008 0.008 -0.035" zaxis="0.17365 0.98481 0"/>
          </body>
        </body>
      </body>
      <!-- R2: right second leg -->
      <body name="R2_coxa" pos="0.04 -0.042 0" xyaxes="0 -1 0 1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="R2_TC" class="TC_R"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="R2_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="R2_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="R2_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="R2_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="R2_foot" class="foot" pos="0 0 -0.07"/>
            <site name="R2_foot" class="foot_site" pos="0 0 -0.07"/>
            <site name="IR_R2" class="ir" pos="0.008 0 -0.035" zaxis="0.98481 0 0.17365"/>
          </body>
        </body>
      </body>
      <!-- R3: right third leg -->
      <body name="R3_coxa" pos="-0.035 -0.042 0" xyaxes="0 -1 0 1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="R3_TC" class="TC_R"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="R3_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="R3_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="R3_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="R3_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="R3_foot" class="foot" pos="0 0 -0.07"/>
            <site name="R3_foot" class="foot_site" pos="0 0 -0.07"/>
          </body>
        </body>
      </body>
      <!-- R4: right hind leg -->
      <body name="R4_coxa" pos="-0.11 -0.035 0" xyaxes="0 -1 0 1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="R4_TC" class="TC_R"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="R4_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="R4_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="R4_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="R4_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="R4_foot" class="foot" pos="0 0 -0.07"/>
            <site name="R4_foot" class="foot_site" pos="0 0 -0.07"/>
          </body>
        </body>
      </body>
      <!-- L1: left front leg -->
      <body name="L1_coxa" pos="0.115 0.035 0" xyaxes="0 1 0 -1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="L1_TC" class="TC_L"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="L1_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="L1_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="L1_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="L1_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="L1_foot" class="foot" pos="0 0 -0.07"/>
            <site name="L1_foot" class="foot_site" pos="0 0 -0.07"/>
            <site name="IR_L1" class="ir" pos="0.008 -0.008 -0.035" zaxis="0.17365 -0.98481 0"/>
          </body>
        </body>
      </body>
      <!-- L2: left second leg -->
      <body name="L2_coxa" pos="0.04 0.042 0" xyaxes="0 1 0 -1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="L2_TC" class="TC_L"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="L2_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="L2_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="L2_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="L2_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="L2_foot" class="foot" pos="0 0 -0.07"/>
            <site name="L2_foot" class="foot_site" pos="0 0 -0.07"/>
            <site name="IR_L2" class="ir" pos="0.008 0 -0.035" zaxis="0.98481 0 0.17365"/>
          </body>
        </body>
      </body>
      <!-- L3: left third leg -->
      <body name="L3_coxa" pos="-0.035 0.042 0" xyaxes="0 1 0 -1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="L3_TC" class="TC_L"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="L3_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="L3_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="L3_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="L3_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="L3_foot" class="foot" pos="0 0 -0.07"/>
            <site name="L3_foot" class="foot_site" pos="0 0 -0.07"/>
          </body>
        </body>
      </body>
      <!-- L4: left hind leg -->
      <body name="L4_coxa" pos="-0.11 0.035 0" xyaxes="0 1 0 -1 0 0">
        <inertial pos="0.0125 0 0" mass="0.04" diaginertia="5.0833e-06 7.0833e-06 6.1667e-06"/>
        <joint name="L4_TC" class="TC_L"/>
        <geom class="coxa_visual" pos="0.0125 0 0" size="0.0165 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.025 0 0"/>
        <body name="L4_femur" pos="0.025 0 0">
          <inertial pos="0.027 0 0" mass="0.04" diaginertia="2.9467e-06 8.0833e-06 8.3633e-06"/>
          <joint name="L4_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0225 0 0" size="0.0225 0.008 0.006"/>
          <geom class="servo_visual" pos="0.037 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.045 0 0"/>
          <body name="L4_tibia" pos="0.045 0 0">
            <inertial pos="0 0 -0.0315" mass="0.03" diaginertia="1.273e-05 1.273e-05 9.6e-07"/>
            <joint name="L4_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.07"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.064"/>
            <geom class="foot_visual" pos="0 0 -0.07"/>
            <geom name="L4_foot" class="foot" pos="0 0 -0.07"/>
            <site name="L4_foot" class="foot_site" pos="0 0 -0.07"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- leg servos, in the contract motor order; ctrl = joint target (rad) -->
    <position name="R1_TC" joint="R1_TC" class="wd08"/>
    <position name="R1_CTr" joint="R1_CTr" class="wd08"/>
    <position name="R1_FTi" joint="R1_FTi" class="wd08"/>
    <position name="R2_TC" joint="R2_TC" class="wd08"/>
    <position name="R2_CTr" joint="R2_CTr" class="wd08"/>
    <position name="R2_FTi" joint="R2_FTi" class="wd08"/>
    <position name="R3_TC" joint="R3_TC" class="wd08"/>
    <position name="R3_CTr" joint="R3_CTr" class="wd08"/>
    <position name="R3_FTi" joint="R3_FTi" class="wd08"/>
    <position name="R4_TC" joint="R4_TC" class="wd08"/>
    <position name="R4_CTr" joint="R4_CTr" class="wd08"/>
    <position name="R4_FTi" joint="R4_FTi" class="wd08"/>
    <position name="L1_TC" joint="L1_TC" class="wd08"/>
    <position name="L1_CTr" joint="L1_CTr" class="wd08"/>
    <position name="L1_FTi" joint="L1_FTi" class="wd08"/>
    <position name="L2_TC" joint="L2_TC" class="wd08"/>
    <position name="L2_CTr" joint="L2_CTr" class="wd08"/>
    <position name="L2_FTi" joint="L2_FTi" class="wd08"/>
    <position name="L3_TC" joint="L3_TC" class="wd08"/>
    <position name="L3_CTr" joint="L3_CTr" class="wd08"/>
    <position name="L3_FTi" joint="L3_FTi" class="wd08"/>
    <position name="L4_TC" joint="L4_TC" class="wd08"/>
    <position name="L4_CTr" joint="L4_CTr" class="wd08"/>
    <position name="L4_FTi" joint="L4_FTi" class="wd08"/>
  </actuator>

  <sensor>
    <touch name="contact_R1" site="R1_foot"/>
    <touch name="contact_R2" site="R2_foot"/>
    <touch name="contact_R3" site="R3_foot"/>
    <touch name="contact_R4" site="R4_foot"/>
    <touch name="contact_L1" site="L1_foot"/>
    <touch name="contact_L2" site="L2_foot"/>
    <touch name="contact_L3" site="L3_foot"/>
    <touch name="contact_L4" site="L4_foot"/>
    <rangefinder name="IR_FR" site="IR_FR"/>
    <rangefinder name="IR_FL" site="IR_FL"/>
    <rangefinder name="IR_R1" site="IR_R1"/>
    <rangefinder name="IR_L1" site="IR_L1"/>
    <rangefinder name="IR_R2" site="IR_R2"/>
    <rangefinder name="IR_L2" site="IR_L2"/>
    <rangefinder name="IR_RP" site="IR_RP"/>
    <framezaxis name="trunk_zaxis" objtype="site" objname="imu"/>
    <jointpos name="q_R1_TC" joint="R1_TC"/>
    <jointpos name="q_R1_CTr" joint="R1_CTr"/>
    <jointpos name="q_R1_FTi" joint="R1_FTi"/>
    <jointpos name="q_R2_TC" joint="R2_TC"/>
    <jointpos name="q_R2_CTr" joint="R2_CTr"/>
    <jointpos name="q_R2_FTi" joint="R2_FTi"/>
    <jointpos name="q_R3_TC" joint="R3_TC"/>
    <jointpos name="q_R3_CTr" joint="R3_CTr"/>
    <jointpos name="q_R3_FTi" joint="R3_FTi"/>
    <jointpos name="q_R4_TC" joint="R4_TC"/>
    <jointpos name="q_R4_CTr" joint="R4_CTr"/>
    <jointpos name="q_R4_FTi" joint="R4_FTi"/>
    <jointpos name="q_L1_TC" joint="L1_TC"/>
    <jointpos name="q_L1_CTr" joint="L1_CTr"/>
    <jointpos name="q_L1_FTi" joint="L1_FTi"/>
    <jointpos name="q_L2_TC" joint="L2_TC"/>
    <jointpos name="q_L2_CTr" joint="L2_CTr"/>
    <jointpos name="q_L2_FTi" joint="L2_FTi"/>
    <jointpos name="q_L3_TC" joint="L3_TC"/>
    <jointpos name="q_L3_CTr" joint="L3_CTr"/>
    <jointpos name="q_L3_FTi" joint="L3_FTi"/>
    <jointpos name="q_L4_TC" joint="L4_TC"/>
    <jointpos name="q_L4_CTr" joint="L4_CTr"/>
    <jointpos name="q_L4_FTi" joint="L4_FTi"/>
    <framequat name="trunk_quat" objtype="site" objname="imu"/>
    <gyro name="trunk_gyro" site="imu"/>
    <velocimeter name="trunk_vel" site="imu"/>
  </sensor>

  <keyframe>
    <!-- standing in the stance posture of the walking pattern: TC 0, CTr and FTi at activation -1 -->
    <key name="home"
         qpos="0 0 0.078859 1 0 0 0 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266"
         ctrl="0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266"/>
  </keyframe>

</mujoco>