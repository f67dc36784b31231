<mujoco model="AMOS-WD06">
  <!-- AMOS-WD06 six-legged walking machine (Manoonpong et al., Sect. 2). See README.md. -->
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
    <default class="wd06">
      <joint damping="0.1875" armature="0.002"/>
      <position kp="6.0" forcerange="-1.5 1.5" inheritrange="1"/>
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
      <default class="spring">
        <joint type="slide" axis="0 0 1" range="-0.002 0.01" stiffness="3000.0"
               damping="20.0" armature="0.1" frictionloss="0"/>
      </default>
      <default class="backbone">
        <joint axis="0 -1 0" range="-0.5 0.5" damping="1.0" armature="0.005"/>
        <position kp="100" forcerange="-3 3" inheritrange="1"/>
      </default>
      <default class="tail">
        <joint damping="0.1875" armature="0.002"/>
        <position kp="6" forcerange="-1.5 1.5" inheritrange="1"/>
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
          <geom type="capsule" size="0.006" material="frame"/>
        </default>
        <default class="spring_visual">
          <geom type="capsule" size="0.0042" material="spring"/>
        </default>
        <default class="foot_visual">
          <geom type="sphere" size="0.008" material="rubber"/>
        </default>
      </default>
      <default class="collision">
        <geom group="3" density="0" rgba="0.3 0.6 0.9 0.4" friction="0.8 0.02 0.001"/>
        <default class="coxa">
          <geom type="capsule" size="0.011"/>
        </default>
        <default class="femur">
          <geom type="capsule" size="0.009"/>
        </default>
        <default class="tibia">
          <geom type="capsule" size="0.006"/>
        </default>
        <default class="foot">
          <geom type="sphere" size="0.008" friction="1.0 0.02 0.001" priority="1"
                solref="0.01 1" solimp="0.95 0.99 0.001"/>
        </default>
      </default>
      <default class="foot_site">
        <site type="sphere" size="0.01" rgba="0.2 0.9 0.2 0.3"/>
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
    <!-- central part: middle and hind legs, rear IR, tail -->
    <body name="trunk" pos="0 0 0.095" childclass="wd06">
      <freejoint name="root"/>
      <inertial pos="-0.04 0 0" mass="2.07" diaginertia="0.0022468 0.015534 0.016737"/>
      <geom class="body_visual" pos="-0.0525 0 0" size="0.1475 0.05 0.0275"/>
      <geom name="trunk" class="collision" type="box" pos="-0.0525 0 0" size="0.1475 0.05 0.0275"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <site name="IR_RP" class="ir" pos="-0.205 0 -0.012" zaxis="-1 0 0"/>
      <!-- front part with the forelegs, on the backbone pitch joint BJ (held rigid, paper note 5) -->
      <body name="front" pos="0.10 0 0">
        <inertial pos="0.05 0 0" mass="0.55" diaginertia="0.00048583 0.00057292 0.00082958"/>
        <joint name="BJ" class="backbone"/>
        <geom class="body_visual" pos="0.05 0 0" size="0.047 0.045 0.025"/>
        <geom name="front" class="collision" type="box" pos="0.05 0 0" size="0.047 0.045 0.025"/>
        <site name="IR_FR" class="ir" pos="0.102 -0.03 0" zaxis="0.96593 -0.25882 0"/>
        <site name="IR_FL" class="ir" pos="0.102 0.03 0" zaxis="0.96593 0.25882 0"/>
        <!-- R1: right front leg -->
        <body name="R1_coxa" pos="0.045 -0.045 0" xyaxes="0 -1 0 1 0 0">
          <inertial pos="0.015 0 0" mass="0.085" diaginertia="1.0802e-05 1.7708e-05 1.576e-05"/>
          <joint name="R1_TC" class="TC_R"/>
          <geom class="coxa_visual" pos="0.015 0 0" size="0.019 0.011 0.015"/>
          <geom class="coxa" fromto="0 0 0 0.03 0 0"/>
          <body name="R1_femur" pos="0.03 0 0">
            <inertial pos="0.033 0 0" mass="0.08" diaginertia="5.8933e-06 2.2833e-05 2.3393e-05"/>
            <joint name="R1_CTr" class="CTr"/>
            <geom class="femur_visual" pos="0.0275 0 0" size="0.0275 0.008 0.006"/>
            <geom class="servo_visual" pos="0.047 0 0" size="0.014 0.011 0.01"/>
            <geom class="femur" fromto="0 0 0 0.055 0 0"/>
            <body name="R1_tibia" pos="0.055 0 0">
              <inertial pos="0 0 -0.0285" mass="0.045" diaginertia="1.2904e-05 1.2904e-05 1.44e-06"/>
              <joint name="R1_FTi" class="FTi"/>
              <geom class="tibia_visual" fromto="0 0 0 0 0 -0.057"/>
              <geom class="tibia" fromto="0 0 0 0 0 -0.057"/>
              <site name="IR_R1" class="ir" pos="0.008 0.008 -0.035" zaxis="0.17365 0.98481 0"/>
              <!-- compliant tibia: spring-damped slide along the tibia, + = compression -->
              <body name="R1_foot" pos="0 0 -0.057">
                <inertial pos="0 0 -0.0196" mass="0.02" diaginertia="1.4867e-06 1.4867e-06 3.6e-07"/>
                <joint name="R1_spring" class="spring"/>
                <geom class="spring_visual" fromto="0 0 0.01 0 0 -0.028"/>
                <geom class="foot_visual" pos="0 0 -0.028"/>
                <geom name="R1_foot" class="foot" pos="0 0 -0.028"/>
                <site name="R1_foot" class="foot_site" pos="0 0 -0.028"/>
              </body>
            </body>
          </body>
        </body>
        <!-- L1: left front leg -->
        <body name="L1_coxa" pos="0.045 0.045 0" xyaxes="0 1 0 -1 0 0">
          <inertial pos="0.015 0 0" mass="0.085" diaginertia="1.0802e-05 1.7708e-05 1.576e-05"/>
          <joint name="L1_TC" class="TC_L"/>
          <geom class="coxa_visual" pos="0.015 0 0" size="0.019 0.011 0.015"/>
          <geom class="coxa" fromto="0 0 0 0.03 0 0"/>
          <body name="L1_femur" pos="0.03 0 0">
            <inertial pos="0.033 0 0" mass="0.08" diaginertia="5.8933e-06 2.2833e-05 2.3393e-05"/>
            <joint name="L1_CTr" class="CTr"/>
            <geom class="femur_visual" pos="0.0275 0 0" size="0.0275 0.008 0.006"/>
            <geom class="servo_visual" pos="0.047 0 0" size="0.014 0.011 0.01"/>
            <geom class="femur" fromto="0 0 0 0.055 0 0"/>
            <body name="L1_tibia" pos="0.055 0 0">
              <inertial pos="0 0 -0.0285" mass="0.045" diaginertia="1.2904e-05 1.2904e-05 1.44e-06"/>
              <joint name="L1_FTi" class="FTi"/>
              <geom class="tibia_visual" fromto="0 0 0 0 0 -0.057"/>
              <geom class="tibia" fromto="0 0 0 0 0 -0.057"/>
              <site name="IR_L1" class="ir" pos="0.008 -0.008 -0.035" zaxis="0.17365 -0.98481 0"/>
              <!-- compliant tibia: spring-damped slide along the tibia, + = compression -->
              <body name="L1_foot" pos="0 0 -0.057">
                <inertial pos="0 0 -0.0196" mass="0.02" diaginertia="1.4867e-06 1.4867e-06 3.6e-07"/>
                <joint name="L1_spring" class="spring"/>
                <geom class="spring_visual" fromto="0 0 0.01 0 0 -0.028"/>
                <geom class="foot_visual" pos="0 0 -0.028"/>
                <geom name="L1_foot" class="foot" pos="0 0 -0.028"/>
                <site name="L1_foot" class="foot_site" pos="0 0 -0.028"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <!-- R2: right middle leg -->
      <body name="R2_coxa" pos="0.015 -0.05 0" xyaxes="0 -1 0 1 0 0">
        <inertial pos="0.015 0 0" mass="0.085" diaginertia="1.0802e-05 1.7708e-05 1.576e-05"/>
        <joint name="R2_TC" class="TC_R"/>
        <geom class="coxa_visual" pos="0.015 0 0" size="0.019 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.03 0 0"/>
        <body name="R2_femur" pos="0.03 0 0">
          <inertial pos="0.033 0 0" mass="0.08" diaginertia="5.8933e-06 2.2833e-05 2.3393e-05"/>
          <joint name="R2_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0275 0 0" size="0.0275 0.008 0.006"/>
          <geom class="servo_visual" pos="0.047 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.055 0 0"/>
          <body name="R2_tibia" pos="0.055 0 0">
            <inertial pos="0 0 -0.0285" mass="0.045" diaginertia="1.2904e-05 1.2904e-05 1.44e-06"/>
            <joint name="R2_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.057"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.057"/>
            <site name="IR_R2" class="ir" pos="0.008 0 -0.035" zaxis="0.98481 0 0.17365"/>
            <!-- compliant tibia: spring-damped slide along the tibia, + = compression -->
            <body name="R2_foot" pos="0 0 -0.057">
              <inertial pos="0 0 -0.0196" mass="0.02" diaginertia="1.4867e-06 1.4867e-06 3.6e-07"/>
              <joint name="R2_spring" class="spring"/>
              <geom class="spring_visual" fromto="0 0 0.01 0 0 -0.028"/>
              <geom class="foot_visual" pos="0 0 -0.028"/>
              <geom name="R2_foot" class="foot" pos="0 0 -0.028"/>
              <site name="R2_foot" class="foot_site" pos="0 0 -0.028"/>
            </body>
          </body>
        </body>
      </body>
      <!-- R3: right hind leg -->
      <body name="R3_coxa" pos="-0.12 -0.05 0" xyaxes="0 -1 0 1 0 0">
        <inertial pos="0.015 0 0" mass="0.085" diaginertia="1.0802e-05 1.7708e-05 1.576e-05"/>
        <joint name="R3_TC" class="TC_R"/>
        <geom class="coxa_visual" pos="0.015 0 0" size="0.019 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.03 0 0"/>
        <body name="R3_femur" pos="0.03 0 0">
          <inertial pos="0.033 0 0" mass="0.08" diaginertia="5.8933e-06 2.2833e-05 2.3393e-05"/>
          <joint name="R3_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0275 0 0" size="0.0275 0.008 0.006"/>
          <geom class="servo_visual" pos="0.047 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.055 0 0"/>
          <body name="R3_tibia" pos="0.055 0 0">
            <inertial pos="0 0 -0.0285" mass="0.045" diaginertia="1.2904e-05 1.2904e-05 1.44e-06"/>
            <joint name="R3_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.057"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.057"/>
            <!-- compliant tibia: spring-damped slide along the tibia, + = compression -->
            <body name="R3_foot" pos="0 0 -0.057">
              <inertial pos="0 0 -0.0196" mass="0.02" diaginertia="1.4867e-06 1.4867e-06 3.6e-07"/>
              <joint name="R3_spring" class="spring"/>
              <geom class="spring_visual" fromto="0 0 0.01 0 0 -0.028"/>
              <geom class="foot_visual" pos="0 0 -0.028"/>
              <geom name="R3_foot" class="foot" pos="0 0 -0.028"/>
              <site name="R3_foot" class="foot_site" pos="0 0 -0.028"/>
            </body>
          </body>
        </body>
      </body>
      <!-- L2: left middle leg -->
      <body name="L2_coxa" pos="0.015 0.05 0" xyaxes="0 1 0 -1 0 0">
        <inertial pos="0.015 0 0" mass="0.085" diaginertia="1.0802e-05 1.7708e-05 1.576e-05"/>
        <joint name="L2_TC" class="TC_L"/>
        <geom class="coxa_visual" pos="0.015 0 0" size="0.019 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.03 0 0"/>
        <body name="L2_femur" pos="0.03 0 0">
          <inertial pos="0.033 0 0" mass="0.08" diaginertia="5.8933e-06 2.2833e-05 2.3393e-05"/>
          <joint name="L2_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0275 0 0" size="0.0275 0.008 0.006"/>
          <geom class="servo_visual" pos="0.047 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.055 0 0"/>
          <body name="L2_tibia" pos="0.055 0 0">
            <inertial pos="0 0 -0.0285" mass="0.045" diaginertia="1.2904e-05 1.2904e-05 1.44e-06"/>
            <joint name="L2_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.057"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.057"/>
            <site name="IR_L2" class="ir" pos="0.008 0 -0.035" zaxis="0.98481 0 0.17365"/>
            <!-- compliant tibia: spring-damped slide along the tibia, + = compression -->
            <body name="L2_foot" pos="0 0 -0.057">
              <inertial pos="0 0 -0.0196" mass="0.02" diaginertia="1.4867e-06 1.4867e-06 3.6e-07"/>
              <joint name="L2_spring" class="spring"/>
              <geom class="spring_visual" fromto="0 0 0.01 0 0 -0.028"/>
              <geom class="foot_visual" pos="0 0 -0.028"/>
              <geom name="L2_foot" class="foot" pos="0 0 -0.028"/>
              <site name="L2_foot" class="foot_site" pos="0 0 -0.028"/>
            </body>
          </body>
        </body>
      </body>
      <!-- L3: left hind leg -->
      <body name="L3_coxa" pos="-0.12 0.05 0" xyaxes="0 1 0 -1 0 0">
        <inertial pos="0.015 0 0" mass="0.085" diaginertia="1.0802e-05 1.7708e-05 1.576e-05"/>
        <joint name="L3_TC" class="TC_L"/>
        <geom class="coxa_visual" pos="0.015 0 0" size="0.019 0.011 0.015"/>
        <geom class="coxa" fromto="0 0 0 0.03 0 0"/>
        <body name="L3_femur" pos="0.03 0 0">
          <inertial pos="0.033 0 0" mass="0.08" diaginertia="5.8933e-06 2.2833e-05 2.3393e-05"/>
          <joint name="L3_CTr" class="CTr"/>
          <geom class="femur_visual" pos="0.0275 0 0" size="0.0275 0.008 0.006"/>
          <geom class="servo_visual" pos="0.047 0 0" size="0.014 0.011 0.01"/>
          <geom class="femur" fromto="0 0 0 0.055 0 0"/>
          <body name="L3_tibia" pos="0.055 0 0">
            <inertial pos="0 0 -0.0285" mass="0.045" diaginertia="1.2904e-05 1.2904e-05 1.44e-06"/>
            <joint name="L3_FTi" class="FTi"/>
            <geom class="tibia_visual" fromto="0 0 0 0 0 -0.057"/>
            <geom class="tibia" fromto="0 0 0 0 0 -0.057"/>
            <!-- compliant tibia: spring-damped slide along the tibia, + = compression -->
            <body name="L3_foot" pos="0 0 -0.057">
              <inertial pos="0 0 -0.0196" mass="0.02" diaginertia="1.4867e-06 1.4867e-06 3.6e-07"/>
              <joint name="L3_spring" class="spring"/>
              <geom class="spring_visual" fromto="0 0 0.01 0 0 -0.028"/>
              <geom class="foot_visual" pos="0 0 -0.028"/>
              <geom name="L3_foot" class="foot" pos="0 0 -0.028"/>
              <site name="L3_foot" class="foot_site" pos="0 0 -0.028"/>
            </body>
          </body>
        </body>
      </body>
      <!-- 2-DOF tail carrying the camera; raised 0.5 rad at home so the IR_RP ray passes beneath -->
      <body name="tail_base" pos="-0.205 0 0.02">
        <inertial pos="-0.01 0 0" mass="0.08" diaginertia="1.2e-05 1.2e-05 1.2e-05"/>
        <joint name="tail_yaw" class="tail" axis="0 0 1" range="-1.0 1.0"/>
        <geom class="servo_visual" pos="-0.01 0 0" size="0.012 0.01 0.012"/>
        <body name="tail" pos="-0.015 0 0">
          <inertial pos="-0.05 0 0" mass="0.12" diaginertia="8.64e-06 0.00010432 0.00010432"/>
          <joint name="tail_pitch" class="tail" axis="0 1 0" range="-0.3 1.2"/>
          <geom class="femur_visual" pos="-0.04 0 0" size="0.04 0.006 0.005"/>
          <geom class="servo_visual" name="camera" pos="-0.085 0 0.005" size="0.012 0.012 0.01"/>
          <geom name="tail" class="collision" type="capsule" fromto="-0.005 0 0 -0.09 0 0" size="0.01"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- leg servos, in the contract motor order; ctrl = joint target (rad) -->
    <position name="R1_TC" joint="R1_TC" class="wd06"/>
    <position name="R1_CTr" joint="R1_CTr" class="wd06"/>
    <position name="R1_FTi" joint="R1_FTi" class="wd06"/>
    <position name="R2_TC" joint="R2_TC" class="wd06"/>
    <position name="R2_CTr" joint="R2_CTr" class="wd06"/>
    <position name="R2_FTi" joint="R2_FTi" class="wd06"/>
    <position name="R3_TC" joint="R3_TC" class="wd06"/>
    <position name="R3_CTr" joint="R3_CTr" class="wd06"/>
    <position name="R3_FTi" joint="R3_FTi" class="wd06"/>
    <position name="L1_TC" joint="L1_TC" class="wd06"/>
    <position name="L1_CTr" joint="L1_CTr" class="wd06"/>
    <position name="L1_FTi" joint="L1_FTi" class="wd06"/>
    <position name="L2_TC" joint="L2_TC" class="wd06"/>
    <position name="L2_CTr" joint="L2_CTr" class="wd06"/>
    <position name="L2_FTi" joint="L2_FTi" class="wd06"/>
    <position name="L3_TC" joint="L3_TC" class="wd06"/>
    <position name="L3_CTr" joint="L3_CTr" class="wd06"/>
    <position name="L3_FTi" joint="L3_FTi" class="wd06"/>
    <!-- not driven by the leg controller: hold their targets -->
    <position name="BJ" joint="BJ" class="backbone"/>
    <position name="tail_yaw" joint="tail_yaw" class="tail"/>
    <position name="tail_pitch" joint="tail_pitch" class="tail"/>
  </actuator>

  <sensor>
    <touch name="contact_R1" site="R1_foot"/>
    <touch name="contact_R2" site="R2_foot"/>
    <touch name="contact_R3" site="R3_foot"/>
    <touch name="contact_L1" site="L1_foot"/>
    <touch name="contact_L2" site="L2_foot"/>
    <touch name="contact_L3" site="L3_foot"/>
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
    <jointpos name="q_L1_TC" joint="L1_TC"/>
    <jointpos name="q_L1_CTr" joint="L1_CTr"/>
    <jointpos name="q_L1_FTi" joint="L1_FTi"/>
    <jointpos name="q_L2_TC" joint="L2_TC"/>
    <jointpos name="q_L2_CTr" joint="L2_CTr"/>
    <jointpos name="q_L2_FTi" joint="L2_FTi"/>
    <jointpos name="q_L3_TC" joint="L3_TC"/>
    <jointpos name="q_L3_CTr" joint="L3_CTr"/>
    <jointpos name="q_L3_FTi" joint="L3_FTi"/>
    <framequat name="trunk_quat" objtype="site" objname="imu"/>
    <gyro name="trunk_gyro" site="imu"/>
    <velocimeter name="trunk_vel" site="imu"/>
  </sensor>

  <keyframe>
    <!-- standing in the stance posture of the walking pattern: TC 0, CTr and FTi at activation -1 -->
    <key name="home"
         qpos="0 0 0.094881 1 0 0 0 0 0 -0.087266 -0.087266 0.0016465 0 -0.087266 -0.087266 0.0016465 0 -0.087266 -0.087266 0.0021925 0 -0.087266 -0.087266 0.0027459 0 -0.087266 -0.087266 0.0021925 0 -0.087266 -0.087266 0.0027459 0 0.5"
         ctrl="0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 -0.087266 -0.087266 0 0 0.5"/>
  </keyframe>

</mujoco>