<?xml version="1.0" ?>
<!-- Door on a hinge post, already inside [-1,1]^3 (normalisation scale 1 - 1e-6): the panel spans world
     x [-0.9, 1], y [-0.05, 0.05], z [-1, 1] at rest and turns about the vertical line x = -0.9, y = 0. -->
<robot name="door_fixture">
	<link name="post">
		<visual><geometry><mesh filename="textured_objs/post.obj"/></geometry></visual>
		<collision><geometry><mesh filename="textured_objs/post.obj"/></geometry></collision>
	</link>
	<link name="door">
		<visual><geometry><mesh filename="textured_objs/door.obj"/></geometry></visual>
		<collision><geometry><mesh filename="textured_objs/door.obj"/></geometry></collision>
	</link>
	<joint name="hinge" type="revolute">
		<origin xyz="-0.9 0 0"/>
		<axis xyz="0 0 1"/>
		<parent link="post"/>
		<child link="door"/>
		<limit lower="0" upper="1.5707963267948966"/>
	</joint>
</robot>
