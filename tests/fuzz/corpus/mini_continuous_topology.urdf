<robot name="mini">
<link name="body"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial></link>
<joint name="a_1" type="continuous"><origin xyz="0.2 0.1 0" rpy="0 0 0"/><parent link="body"/><child link="a_a"/><axis xyz="1 0 0"/></joint>
<link name="a_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="a_2" type="continuous"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="a_a"/><child link="a_b"/><axis xyz="0 1 0"/></joint>
<link name="a_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="a_bx" type="fixed"><origin xyz="0 0 -0.1" rpy="0.2 0 0"/><parent link="a_b"/><child link="a_bb"/></joint>
<link name="a_bb"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial></link>
<joint name="a_3" type="continuous"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="a_b"/><child link="a_c"/><axis xyz="0 1 0"/></joint>
<link name="a_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="a_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="a_c"/><child link="a_foot"/></joint>
<link name="a_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="b_1" type="continuous"><origin xyz="0.2 -0.1 0" rpy="0 0 0"/><parent link="body"/><child link="b_a"/><axis xyz="1 0 0"/></joint>
<link name="b_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="b_2" type="continuous"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="b_a"/><child link="b_b"/><axis xyz="0 1 0"/></joint>
<link name="b_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="b_bx" type="fixed"><origin xyz="0 0 -0.1" rpy="0.2 0 0"/><parent link="b_b"/><child link="b_bb"/></joint>
<link name="b_bb"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial></link>
<joint name="b_3" type="continuous"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="b_b"/><child link="b_c"/><axis xyz="0 1 0"/></joint>
<link name="b_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="b_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="b_c"/><child link="b_foot"/></joint>
<link name="b_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="c_1" type="continuous"><origin xyz="-0.2 0.1 0" rpy="0 0 0"/><parent link="body"/><child link="c_a"/><axis xyz="1 0 0"/></joint>
<link name="c_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="c_2" type="continuous"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="c_a"/><child link="c_b"/><axis xyz="0 1 0"/></joint>
<link name="c_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="c_bx" type="fixed"><origin xyz="0 0 -0.1" rpy="0.2 0 0"/><parent link="c_b"/><child link="c_bb"/></joint>
<link name="c_bb"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial></link>
<joint name="c_3" type="continuous"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="c_b"/><child link="c_c"/><axis xyz="0 1 0"/></joint>
<link name="c_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="c_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="c_c"/><child link="c_foot"/></joint>
<link name="c_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="d_1" type="continuous"><origin xyz="-0.2 -0.1 0" rpy="0 0 0"/><parent link="body"/><child link="d_a"/><axis xyz="1 0 0"/></joint>
<link name="d_a"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="d_2" type="continuous"><origin xyz="0 0 0" rpy="0 0.1 0"/><parent link="d_a"/><child link="d_b"/><axis xyz="0 1 0"/></joint>
<link name="d_b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
<joint name="d_bx" type="fixed"><origin xyz="0 0 -0.1" rpy="0.2 0 0"/><parent link="d_b"/><child link="d_bb"/></joint>
<link name="d_bb"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial></link>
<joint name="d_3" type="continuous"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="d_b"/><child link="d_c"/><axis xyz="0 1 0"/></joint>
<link name="d_c"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="d_f" type="fixed"><origin xyz="0 0 -0.2" rpy="0 0 0"/><parent link="d_c"/><child link="d_foot"/></joint>
<link name="d_foot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
</robot>
