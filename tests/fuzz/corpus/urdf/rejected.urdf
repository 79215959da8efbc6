<robot name="bad">
  <link name="a"/><link name="b"/>
  <joint name="f" type="floating"><parent link="a"/><child link="b"/></joint>
  <joint name="m" type="revolute"><parent link="a"/><child link="b"/><mimic joint="f"/></joint>
</robot>
