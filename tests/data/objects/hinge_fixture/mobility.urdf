<?xml version="1.0" ?>
<!-- Hand-checked loader fixture (see tests/datagen_objects/test_load_object.cpp for the expected numbers).
     Joints are deliberately not in tree order; the base joint turns Y-up into Z-up like PartNet-Mobility's. -->
<robot name="hinge_fixture">
	<link name="base"/>
	<link name="flap">
		<visual name="plate">
			<origin xyz="0 0 0"/>
			<geometry><mesh filename="textured_objs/plate.obj"/></geometry>
		</visual>
		<collision>
			<origin xyz="0 0 0"/>
			<geometry><mesh filename="textured_objs/plate.obj"/></geometry>
		</collision>
	</link>
	<joint name="hinge" type="revolute">
		<origin xyz="0 2 1"/>
		<axis xyz="0 0 1"/>
		<child link="flap"/>
		<parent link="body"/>
		<limit lower="-0.0" upper="1.5707963267948966"/>
	</joint>
	<link name="knob">
		<visual name="knob">
			<origin xyz="0 0 0"/>
			<geometry><mesh filename="textured_objs/knob.obj"/></geometry>
		</visual>
	</link>
	<joint name="slider" type="prismatic">
		<origin xyz="0 1 0"/>
		<axis xyz="0 0.6 0.8"/>
		<child link="knob"/>
		<parent link="body"/>
		<limit lower="0.25" upper="-0.5"/>
	</joint>
	<link name="body">
		<visual name="cube">
			<origin xyz="0 1 0"/>
			<geometry><mesh filename="textured_objs/cube.obj"/></geometry>
		</visual>
		<collision>
			<origin xyz="0 1 0"/>
			<geometry><mesh filename="textured_objs/cube.obj"/></geometry>
		</collision>
	</link>
	<joint name="mount" type="fixed">
		<origin rpy="1.570796326794897 0 -1.570796326794897" xyz="0 0 0"/>
		<child link="body"/>
		<parent link="base"/>
	</joint>
</robot>
