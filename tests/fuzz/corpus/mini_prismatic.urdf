<robot name="mini">
<link name="body"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial></link>
<joint name="FL_1" type="revolute"><origin xyz="0.2 0.1 0" rpy="0 0 0"/><parent link="body"/><child link="FL_a"/><axis xyz="1 0 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="FL_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="FL_2" type="revolute"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="FL_a"/><child link="FL_b"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="FL_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="FL_3" type="prismatic"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="FL_b"/><child link="FL_c"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="FL_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="FL_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="FL_c"/><child link="FL_foot"/></joint>
<link name="FL_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="FR_1" type="revolute"><origin xyz="0.2 -0.1 0" rpy="0 0 0"/><parent link="body"/><child link="FR_a"/><axis xyz="1 0 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="FR_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="FR_2" type="revolute"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="FR_a"/><child link="FR_b"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="FR_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="FR_3" type="revolute"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="FR_b"/><child link="FR_c"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="FR_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="FR_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="FR_c"/><child link="FR_foot"/></joint>
<link name="FR_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="RL_1" type="revolute"><origin xyz="-0.2 0.1 0" rpy="0 0 0"/><parent link="body"/><child link="RL_a"/><axis xyz="1 0 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="RL_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="RL_2" type="revolute"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="RL_a"/><child link="RL_b"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="RL_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="RL_3" type="revolute"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="RL_b"/><child link="RL_c"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="RL_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="RL_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="RL_c"/><child link="RL_foot"/></joint>
<link name="RL_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="RR_1" type="revolute"><origin xyz="-0.2 -0.1 0" rpy="0 0 0"/><parent link="body"/><child link="RR_a"/><axis xyz="1 0 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="RR_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="RR_2" type="revolute"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="RR_a"/><child link="RR_b"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="RR_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="RR_3" type="revolute"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="RR_b"/><child link="RR_c"/><axis xyz="0 1 0"/><limit effort="10" velocity="10" lower="-1" upper="1"/></joint>
<link name="RR_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="RR_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="RR_c"/><child link="RR_foot"/></joint>
<link name="RR_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
</robot>
