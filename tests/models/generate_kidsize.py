#!/usr/bin/env python3
"""Generates capstep's second robot, an 18-DOF kid-size humanoid about half the teen-size robot's
height (python3 standard library only), as a ROS package:

    tests/models/kidsize_description/package.xml
    tests/models/kidsize_description/urdf/kidsize.urdf
    tests/models/kidsize_description/meshes/foot.stl   (binary STL, metres)

Run from the repository root:  python3 tests/models/generate_kidsize.py
With --summary it prints the total mass and the zero-pose centre of mass instead.

It has what models/teensize.urdf lacks, as published robots do:
- the hip pitch axis 12 mm ahead of the hip yaw axis and 8 mm below the hip roll axis (the hip
  axes do not meet in one point, so the analytic leg IK does not apply);
- the sole frame 10 mm ahead of and 32 mm below the ankle axes;
- continuous joints (hip yaw, shoulder pitch, neck yaw), whose limits come from the robot config;
- mesh feet (foot.stl), one referenced relative to the URDF, the other through package://;
- a <transmission>, a <gazebo> and a <ros2_control> block, which capstep ignores;
- a root link called base_link and an IMU frame turned 90 deg about z.

Masses are round figures for a 3.3 kg robot (not a segment table); inertias are those of solid
boxes or cylinders of the link's mass about the link's CoM. Servos (ROBOTIS e-manual, 12 V):
MX-64(2.0) in the legs (6.0 N m, 63 rev/min), MX-28(2.0) in the arms and head (2.5 N m,
55 rev/min).
"""
import math
import os
import struct
import sys

RPM = 2.0 * math.pi / 60.0
SERVOS = {"MX-64": (6.0, 63 * RPM), "MX-28": (2.5, 55 * RPM)}

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.join(HERE, "kidsize_description")

# Dimensions (m).
HIP_Y = 0.045          # hip yaw axes beside the trunk origin
HIP_YAW_Z = -0.03      # hip yaw joint below the trunk origin
HIP_ROLL_Z = -0.025    # hip roll axis below the hip yaw joint
HIP_PITCH = (0.012, 0.0, -0.008)  # hip pitch axis from the hip roll axis (offset: no common point)
THIGH = 0.12
SHANK = 0.12
SOLE = (0.010, 0.0, -0.032)       # sole frame from the ankle axes' intersection
FOOT_LEN, FOOT_W, FOOT_T = 0.12, 0.07, 0.01   # foot plate: length, width, thickness
FOOT_X = 0.015         # foot plate centre ahead of the ankle
CHAMFER = 0.015        # toe corners cut at 45 deg
TRUNK_BOX = (0.08, 0.14, 0.16)
TRUNK_BOX_Z = 0.07
SHOULDER = (0.0, 0.085, 0.12)
ARM = 0.2
NECK_Z = 0.16
HEAD_PITCH_Z = 0.02
HEAD_BOX = 0.08
IMU = (-0.01, 0.0, 0.06)

MASS = {"trunk": 1.5, "hip_yaw": 0.03, "hip_roll": 0.08, "thigh": 0.25, "shank": 0.15,
        "ankle": 0.03, "foot": 0.08, "shoulder": 0.02, "arm": 0.12, "neck": 0.03, "head": 0.25}
BRACKET = 0.03


def box_inertia(m, x, y, z):
    return (m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0)


def cyl_inertia(m, r, h):
    i = m * (3 * r * r + h * h) / 12.0
    return (i, i, m * r * r / 2.0)


links, joints, frames = [], [], []


def link(name, mass, com, inertia, collision=None):
    links.append(dict(name=name, mass=mass, com=com, inertia=inertia, collision=collision))


def joint(name, jtype, parent, child, xyz, axis, lower, upper, servo):
    joints.append(dict(name=name, type=jtype, parent=parent, child=child, xyz=xyz, axis=axis,
                       lower=lower, upper=upper, servo=servo))


def foot_vertices():
    """The foot plate in the foot link frame: a box with its toe corners chamfered."""
    x0, x1 = FOOT_X - FOOT_LEN / 2, FOOT_X + FOOT_LEN / 2
    w = FOOT_W / 2
    z0 = SOLE[2]
    z1 = z0 + FOOT_T
    outline = [(x0, -w), (x1 - CHAMFER, -w), (x1, -w + CHAMFER), (x1, w - CHAMFER),
               (x1 - CHAMFER, w), (x0, w)]
    return outline, z0, z1


def foot_triangles():
    outline, z0, z1 = foot_vertices()
    n = len(outline)
    tris = []
    for k in range(1, n - 1):  # fan: bottom faces down, top faces up
        a, b, c = outline[0], outline[k], outline[k + 1]
        tris.append(((a[0], a[1], z0), (c[0], c[1], z0), (b[0], b[1], z0)))
        tris.append(((a[0], a[1], z1), (b[0], b[1], z1), (c[0], c[1], z1)))
    for k in range(n):
        a, b = outline[k], outline[(k + 1) % n]
        tris.append(((a[0], a[1], z0), (b[0], b[1], z0), (b[0], b[1], z1)))
        tris.append(((a[0], a[1], z0), (b[0], b[1], z1), (a[0], a[1], z1)))
    return tris


def stl_bytes():
    tris = foot_triangles()
    out = bytearray(b"capstep kidsize foot plate, metres".ljust(80, b" "))
    out += struct.pack("<I", len(tris))
    for t in tris:
        u = [t[1][i] - t[0][i] for i in range(3)]
        v = [t[2][i] - t[0][i] for i in range(3)]
        nrm = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        ln = math.sqrt(sum(c * c for c in nrm)) or 1.0
        out += struct.pack("<3f", *(c / ln for c in nrm))
        for p in t:
            out += struct.pack("<3f", *p)
        out += struct.pack("<H", 0)
    return bytes(out)


def build():
    m = MASS
    link("base_link", m["trunk"], (0, 0, 0.05), box_inertia(m["trunk"], *TRUNK_BOX),
         ("box", TRUNK_BOX, (0, 0, TRUNK_BOX_Z)))
    frames.append(("imu_joint", "base_link", "imu_frame", IMU, (0, 0, math.pi / 2)))
    for side, s in (("l", 1), ("r", -1)):
        yaw, roll, thigh, shank, ankle, foot = (f"{side}_hip_yaw_link", f"{side}_hip_roll_link",
                                                f"{side}_thigh_link", f"{side}_shank_link",
                                                f"{side}_ankle_link", f"{side}_foot_link")
        link(yaw, m["hip_yaw"], (0, 0, HIP_ROLL_Z / 2), box_inertia(m["hip_yaw"], BRACKET, BRACKET, BRACKET))
        joint(f"{side}_hip_yaw_joint", "continuous", "base_link", yaw, (0, s * HIP_Y, HIP_YAW_Z),
              (0, 0, 1), 0, 0, "MX-64")
        link(roll, m["hip_roll"], (0.006, 0, -0.004), box_inertia(m["hip_roll"], BRACKET, BRACKET, BRACKET),
             ("box", (BRACKET, BRACKET, BRACKET), (0.006, 0, -0.004)))
        joint(f"{side}_hip_roll_joint", "revolute", yaw, roll, (0, 0, HIP_ROLL_Z), (1, 0, 0),
              -0.4 if s > 0 else -0.7, 0.7 if s > 0 else 0.4, "MX-64")
        link(thigh, m["thigh"], (0, 0, -0.45 * THIGH), cyl_inertia(m["thigh"], 0.022, THIGH),
             ("cylinder", (0.022, THIGH), (0, 0, -THIGH / 2)))
        joint(f"{side}_hip_pitch_joint", "revolute", roll, thigh, HIP_PITCH, (0, 1, 0), -1.8, 0.7, "MX-64")
        link(shank, m["shank"], (0, 0, -0.45 * SHANK), cyl_inertia(m["shank"], 0.02, SHANK),
             ("cylinder", (0.02, SHANK), (0, 0, -SHANK / 2)))
        joint(f"{side}_knee_joint", "revolute", thigh, shank, (0, 0, -THIGH), (0, 1, 0), 0.0, 2.3, "MX-64")
        link(ankle, m["ankle"], (0, 0, 0), box_inertia(m["ankle"], BRACKET, BRACKET, BRACKET))
        joint(f"{side}_ankle_pitch_joint", "revolute", shank, ankle, (0, 0, -SHANK), (0, 1, 0),
              -1.2, 1.0, "MX-64")
        mesh = "../meshes/foot.stl" if s > 0 else "package://kidsize_description/meshes/foot.stl"
        link(foot, m["foot"], (FOOT_X, 0, SOLE[2] + FOOT_T / 2),
             box_inertia(m["foot"], FOOT_LEN, FOOT_W, FOOT_T), ("mesh", mesh, (0, 0, 0)))
        joint(f"{side}_ankle_roll_joint", "revolute", ankle, foot, (0, 0, 0), (1, 0, 0), -0.5, 0.5, "MX-64")
        frames.append((f"{side}_sole_joint", foot, f"{side}_sole", SOLE, (0, 0, 0)))
    for side, s in (("l", 1), ("r", -1)):
        sh, arm = f"{side}_shoulder_link", f"{side}_arm_link"
        link(sh, m["shoulder"], (0, 0, 0), box_inertia(m["shoulder"], BRACKET, BRACKET, BRACKET))
        joint(f"{side}_shoulder_pitch_joint", "continuous", "base_link", sh,
              (SHOULDER[0], s * SHOULDER[1], SHOULDER[2]), (0, 1, 0), 0, 0, "MX-28")
        link(arm, m["arm"], (0, 0, -ARM / 2), cyl_inertia(m["arm"], 0.018, ARM),
             ("cylinder", (0.018, ARM), (0, 0, -ARM / 2)))
        joint(f"{side}_shoulder_roll_joint", "revolute", sh, arm, (0, s * 0.02, 0), (1, 0, 0),
              -0.2 if s > 0 else -2.5, 2.5 if s > 0 else 0.2, "MX-28")
    link("neck_link", m["neck"], (0, 0, HEAD_PITCH_Z / 2), box_inertia(m["neck"], BRACKET, BRACKET, HEAD_PITCH_Z))
    joint("neck_yaw_joint", "continuous", "base_link", "neck_link", (0, 0, NECK_Z), (0, 0, 1), 0, 0, "MX-28")
    link("head_link", m["head"], (0.005, 0, HEAD_BOX / 2), box_inertia(m["head"], HEAD_BOX, HEAD_BOX, HEAD_BOX),
         ("box", (HEAD_BOX, HEAD_BOX, HEAD_BOX), (0, 0, HEAD_BOX / 2)))
    joint("head_pitch_joint", "revolute", "neck_link", "head_link", (0, 0, HEAD_PITCH_Z), (0, 1, 0),
          -0.6, 0.9, "MX-28")


def f(v):
    return " ".join(f"{x:.9g}" if abs(x) > 1e-15 else "0" for x in v)


def geometry(kind, dims):
    if kind == "box":
        return f'<box size="{f(dims)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{dims[0]:.9g}" length="{dims[1]:.9g}"/>'
    return f'<mesh filename="{dims}" scale="1 1 1"/>'


def urdf():
    out = ['<?xml version="1.0"?>',
           "<!-- Generated by tests/models/generate_kidsize.py; edit the generator, not this file. -->",
           '<robot name="capstep_kidsize">']
    for l in links:
        out.append(f'  <link name="{l["name"]}">')
        out.append("    <inertial>")
        out.append(f'      <origin xyz="{f(l["com"])}" rpy="0 0 0"/>')
        out.append(f'      <mass value="{l["mass"]:.9g}"/>')
        ixx, iyy, izz = l["inertia"]
        out.append(f'      <inertia ixx="{ixx:.9g}" ixy="0" ixz="0" iyy="{iyy:.9g}" iyz="0" izz="{izz:.9g}"/>')
        out.append("    </inertial>")
        if l["collision"]:
            kind, dims, org = l["collision"]
            for tag in ("visual", "collision"):
                out.append(f"    <{tag}>")
                out.append(f'      <origin xyz="{f(org)}" rpy="0 0 0"/>')
                out.append(f"      <geometry>{geometry(kind, dims)}</geometry>")
                out.append(f"    </{tag}>")
        out.append("  </link>")
    for _, _, child, _, _ in frames:
        out.append(f'  <link name="{child}"/>')
    for j in joints:
        torque, speed = SERVOS[j["servo"]]
        out.append(f'  <joint name="{j["name"]}" type="{j["type"]}">  <!-- {j["servo"]}(2.0) -->')
        out.append(f'    <parent link="{j["parent"]}"/>')
        out.append(f'    <child link="{j["child"]}"/>')
        out.append(f'    <origin xyz="{f(j["xyz"])}" rpy="0 0 0"/>')
        out.append(f'    <axis xyz="{f(j["axis"])}"/>')
        if j["type"] == "continuous":
            out.append(f'    <limit effort="{torque:.9g}" velocity="{speed:.9g}"/>')
        else:
            out.append(f'    <limit lower="{j["lower"]:.9g}" upper="{j["upper"]:.9g}" effort="{torque:.9g}" '
                       f'velocity="{speed:.9g}"/>')
        out.append("  </joint>")
    for name, parent, child, xyz, rpy in frames:
        out.append(f'  <joint name="{name}" type="fixed">')
        out.append(f'    <parent link="{parent}"/>')
        out.append(f'    <child link="{child}"/>')
        out.append(f'    <origin xyz="{f(xyz)}" rpy="{f(rpy)}"/>')
        out.append("  </joint>")
    out += ['  <transmission name="l_knee_transmission">',
            "    <type>transmission_interface/SimpleTransmission</type>",
            '    <joint name="l_knee_joint">',
            "      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>",
            "    </joint>",
            '    <actuator name="l_knee_servo">',
            "      <mechanicalReduction>1</mechanicalReduction>",
            "    </actuator>",
            "  </transmission>",
            '  <gazebo reference="l_foot_link">',
            "    <mu1>0.9</mu1>",
            "  </gazebo>",
            '  <ros2_control name="kidsize" type="system">',
            '    <joint name="l_knee_joint">',
            '      <command_interface name="position"/>',
            "    </joint>",
            "  </ros2_control>",
            "</robot>"]
    return "\n".join(out) + "\n"


PACKAGE_XML = """<?xml version="1.0"?>
<package format="3">
  <name>kidsize_description</name>
  <version>0.1.0</version>
  <description>capstep's kid-size test humanoid (generated by tests/models/generate_kidsize.py)</description>
  <maintainer email="capstep@example.org">capstep</maintainer>
  <license>BSD-3-Clause</license>
</package>
"""


def rot_z(a, v):
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def summary():
    pos = {"base_link": (0.0, 0.0, 0.0)}
    for j in joints:
        pos[j["child"]] = tuple(a + b for a, b in zip(pos[j["parent"]], j["xyz"]))
    for _, parent, child, xyz, _ in frames:
        pos[child] = tuple(a + b for a, b in zip(pos[parent], xyz))
    total = sum(l["mass"] for l in links)
    com = [sum(l["mass"] * (pos[l["name"]][i] + l["com"][i]) for l in links) / total for i in range(3)]
    sole_z = pos["l_sole"][2]
    print(f"total_mass_kg {total:.9f}")
    print(f"zero_pose_com_in_trunk_m {com[0]:.9f} {com[1]:.9f} {com[2]:.9f}")
    print(f"zero_pose_com_height_above_sole_m {com[2] - sole_z:.9f}")
    print(f"height_sole_to_crown_m {NECK_Z + HEAD_PITCH_Z + HEAD_BOX - sole_z:.9f}")


if __name__ == "__main__":
    build()
    if "--summary" in sys.argv[1:]:
        summary()
        sys.exit(0)
    os.makedirs(os.path.join(PKG, "urdf"), exist_ok=True)
    os.makedirs(os.path.join(PKG, "meshes"), exist_ok=True)
    with open(os.path.join(PKG, "urdf", "kidsize.urdf"), "w") as fh:
        fh.write(urdf())
    with open(os.path.join(PKG, "meshes", "foot.stl"), "wb") as fh:
        fh.write(stl_bytes())
    with open(os.path.join(PKG, "package.xml"), "w") as fh:
        fh.write(PACKAGE_XML)
