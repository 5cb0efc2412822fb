<?xml version="1.0" encoding="utf-8"?>
<!--
  Unitree Go2 quadruped: the quadctl project's own description for dynamics,
  written by models/go2/make_go2_urdf.py (see there) from Unitree's
  go2_description, robots/go2_description/urdf/go2_description.urdf in
  https://github.com/unitreerobotics/unitree_ros (snapshot d6f13aad; the copy
  used is /work/shared/models/unitree_go2/go2_description.urdf, see SOURCE.txt
  there). Unitree's licence for those figures, reproduced as it requires:

    BSD 3-Clause License

    Copyright (c) 2016-2022 HangZhou YuShu TECHNOLOGY CO.,LTD. ("Unitree Robotics")
    All rights reserved.

    Redistribution and use in source and binary forms, with or without
    modification, are permitted provided that the following conditions are met:

    * Redistributions of source code must retain the above copyright notice, this
      list of conditions and the following disclaimer.

    * Redistributions in binary form must reproduce the above copyright notice,
      this list of conditions and the following disclaimer in the documentation
      and/or other materials provided with the distribution.

    * Neither the name of the copyright holder nor the names of its
      contributors may be used to endorse or promote products derived from
      this software without specific prior written permission.

    THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS"
    AND ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE
    IMPLIED WARRANTIES OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE
    DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDER OR CONTRIBUTORS BE LIABLE
    FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL
    DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR
    SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER
    CAUSED AND ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY,
    OR TORT (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE
    OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.

  Rewritten for quadctl: no meshes, materials or sensor links; bodies merged
  (fixed links with mass folded into the moving body they are bolted to, by
  the parallel-axis theorem): base = base 6.921 + Head_upper 0.001
  + Head_lower 0.001 + 4 hip rotors 0.089; hip = hip 0.678 + thigh rotor 0.089;
  thigh = thigh 1.152 + calf rotor 0.089; calf 0.154; foot 0.04 (kept as the
  contact link: sphere of radius 0.022, centre 2 mm behind the foot origin as
  in Unitree's file). Legs FL, FR, RL, RR; joint, foot and leg link names as
  in Unitree's file. Joint limits and efforts as there: hip and thigh 23.7 N m,
  calf 45.43 N m. Total mass 16.087 kg.
-->
<robot name="go2">
  <link name="base">
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.3762 0.0935 0.114"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0.0201530638824 0 -0.00510895535101"/>
      <mass value="7.279"/>
      <inertia ixx="0.0257376189485" ixy="0.00012166" ixz="0.00153423539881" iyy="0.103120953893" iyz="-3.12e-05" izz="0.112809023445"/>
    </inertial>
  </link>
  <!-- FL leg -->
  <joint name="FL_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0.1934 0.0465 0"/>
    <parent link="base"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-1.0472" upper="1.0472" velocity="30.1"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00477340286832 0.00169748370274 -9.2816166884e-05"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="-2.12209933246e-06" ixz="1.0653925502e-06" iyy="0.000998136964786" iyz="-1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0.0955 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-1.5708" upper="3.4907" velocity="30.1"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00347178082192 -0.0230207493956 -0.0303548751007"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="0.000835150918034" izz="0.00109914716517"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" lower="-2.7227" upper="-0.83776" velocity="15.70"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.00548 -0.000975 -0.115"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="8.28e-06" izz="3.29e-05"/>
    </inertial>
  </link>
  <joint name="FL_foot_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <collision>
      <origin rpy="0 0 0" xyz="-0.002 0 0"/>
      <geometry>
        <sphere radius="0.022"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
  </link>
  <!-- FR leg -->
  <joint name="FR_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0.1934 -0.0465 0"/>
    <parent link="base"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-1.0472" upper="1.0472" velocity="30.1"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00477340286832 -0.00169748370274 -9.2816166884e-05"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="2.12209933246e-06" ixz="1.0653925502e-06" iyy="0.000998136964786" iyz="1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.0955 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-1.5708" upper="3.4907" velocity="30.1"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00347178082192 0.0230207493956 -0.0303548751007"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="-9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="-0.000835150918034" izz="0.00109914716517"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" lower="-2.7227" upper="-0.83776" velocity="15.70"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.00548 0.000975 -0.115"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="-3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="-8.28e-06" izz="3.29e-05"/>
    </inertial>
  </link>
  <joint name="FR_foot_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <collision>
      <origin rpy="0 0 0" xyz="-0.002 0 0"/>
      <geometry>
        <sphere radius="0.022"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
  </link>
  <!-- RL leg -->
  <joint name="RL_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="-0.1934 0.0465 0"/>
    <parent link="base"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-1.0472" upper="1.0472" velocity="30.1"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="0.00477340286832 0.00169748370274 -9.2816166884e-05"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="2.12209933246e-06" ixz="-1.0653925502e-06" iyy="0.000998136964786" iyz="-1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0.0955 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-0.5236" upper="4.5379" velocity="30.1"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00347178082192 -0.0230207493956 -0.0303548751007"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="0.000835150918034" izz="0.00109914716517"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" lower="-2.7227" upper="-0.83776" velocity="15.70"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.00548 -0.000975 -0.115"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="8.28e-06" izz="3.29e-05"/>
    </inertial>
  </link>
  <joint name="RL_foot_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <collision>
      <origin rpy="0 0 0" xyz="-0.002 0 0"/>
      <geometry>
        <sphere radius="0.022"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
  </link>
  <!-- RR leg -->
  <joint name="RR_hip_joint" type="revolute">
    <origin rpy="0 0 0" xyz="-0.1934 -0.0465 0"/>
    <parent link="base"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" lower="-1.0472" upper="1.0472" velocity="30.1"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin rpy="0 0 0" xyz="0.00477340286832 -0.00169748370274 -9.2816166884e-05"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="-2.12209933246e-06" ixz="-1.0653925502e-06" iyy="0.000998136964786" iyz="1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.0955 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" lower="-0.5236" upper="4.5379" velocity="30.1"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00347178082192 0.0230207493956 -0.0303548751007"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="-9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="-0.000835150918034" izz="0.00109914716517"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" lower="-2.7227" upper="-0.83776" velocity="15.70"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin rpy="0 0 0" xyz="0.00548 0.000975 -0.115"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="-3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="-8.28e-06" izz="3.29e-05"/>
    </inertial>
  </link>
  <joint name="RR_foot_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 -0.213"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <collision>
      <origin rpy="0 0 0" xyz="-0.002 0 0"/>
      <geometry>
        <sphere radius="0.022"/>
      </geometry>
    </collision>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
  </link>
</robot>
