<?xml version="1.0" ?>
<!-- Drawer in an open-front carcass, already inside [-1,1]^3: the drawer box spans x [-0.9, 1], y [-0.8, 0.8],
     z [-0.5, 0.5] at rest and slides out along +x up to 1.0. Its convex hull lies inside the carcass's hull, so
     the simulation must not collide the object's own links. -->
<robot name="drawer_fixture">
	<link name="carcass">
		<visual><geometry><mesh filename="textured_objs/carcass.obj"/></geometry></visual>
		<collision><geometry><mesh filename="textured_objs/carcass.obj"/></geometry></collision>
	</link>
	<link name="drawer">
		<visual><geometry><mesh filename="textured_objs/drawer.obj"/></geometry></visual>
		<collision><geometry><mesh filename="textured_objs/drawer.obj"/></geometry></collision>
	</link>
	<joint name="slide" type="prismatic">
		<origin xyz="0 0 0"/>
		<axis xyz="1 0 0"/>
		<parent link="carcass"/>
		<child link="drawer"/>
		<limit lower="0" upper="1.0"/>
	</joint>
</robot>
