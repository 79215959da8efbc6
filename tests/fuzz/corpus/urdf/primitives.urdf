<?xml version="1.0"?>
<robot name="arm">
  <link name="base"><collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.1" length="0.2"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0 0 0.25" rpy="0 0 0"/><geometry><box size="0.1 0.1 0.5"/></geometry></collision></link>
  <link name="fore"><collision><geometry><sphere radius="0.08"/></geometry></collision>
                    <collision><origin xyz="0.1 0 0"/><geometry><mesh filename="part.stl" scale="2 2 2"/></geometry></collision></link>
  <link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="upper"/><child link="fore"/><origin xyz="0 0 0.5" rpy="1.57 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="10" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="fore"/><child link="tool0"/><axis xyz="0 1 0"/></joint>
</robot>
