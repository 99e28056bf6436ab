#!/usr/bin/env python3
"""Generates models/teensize.urdf, capstep's 20-DOF teen-size humanoid (python3 standard library only).

Run from the repository root:  python3 models/generate_teensize.py > models/teensize.urdf
With --summary it prints the total mass and the zero-pose centre of mass instead (the figures the
tests check, documented in docs/model.md).

Mass distribution: Dempster (1955) segment parameters as tabulated by Winter, "Biomechanics and
Motor Control of Human Movement", 4th ed. (2009), Table 4.1 -- fraction of total body mass, and CoM
location as a fraction of segment length from the proximal end:
    hand 0.006 / 0.506, forearm 0.016 / 0.430, upper arm 0.028 / 0.436,
    forearm + hand 0.022 / 0.682 (elbow to wrist), foot 0.0145 / 0.50 (heel to toe),
    leg (shank) 0.0465 / 0.433, thigh 0.100 / 0.433, head + neck 0.081 / 1.000 (C7-T1 to ear canal),
    trunk 0.497 / 0.50 (greater trochanter to glenohumeral joint).
Where a segment is made of several robot links (servo brackets), the segment's mass is split over
them and the main link's CoM is placed so that the segment's combined CoM sits where the table puts
it. Inertias are those of a solid box or cylinder with the link's mass and its collision geometry,
about the link CoM.

Servos (ROBOTIS e-manual, MX series (2.0) and XM540-W270, at the 12 V supply): MX-106(2.0) 8.4 N*m
stall torque, 45 rev/min no-load speed; MX-64(2.0) 6.0 N*m, 63 rev/min; XM540-W270 10.6 N*m,
30 rev/min. Legs use MX-106(2.0); hip pitch carries two MX-106(2.0) in parallel (MX-106 dual
master/slave mode) because single support at a bent knee needs more than one servo's 8.4 N*m: ~12 kg
above the knee with the CoM ~0.1 m behind/in front of it is ~12 N*m. The knee carries two XM540-W270
in parallel (21.2 N*m): the balanced crouches a get-up passes through hold 17-20.5 N*m per knee
(scripts/pose_statics.py, docs/motions.md), more than two MX-106 (16.8). Arms and head use MX-64(2.0).
"""
import math
import sys

TOTAL_MASS = 13.5  # kg
SUPPLY_V = 12.0
RPM = 2.0 * math.pi / 60.0
SERVOS = {  # model: (stall torque N*m, no-load speed rad/s) at SUPPLY_V
    "MX-106": (8.4, 45 * RPM),
    "MX-64": (6.0, 63 * RPM),
    "XM540-W270": (10.6, 30 * RPM),
}

# Dimensions (m).
HIP_Y = 0.08          # lateral offset of each hip yaw axis from the trunk origin
HIP_DROP = 0.06       # hip yaw joint to hip roll/pitch intersection
THIGH = 0.28
SHANK = 0.28
ANKLE_H = 0.045       # ankle roll/pitch intersection above the sole
FOOT = (0.22, 0.12, 0.02)  # sole length, width, plate thickness
FOOT_X = 0.02         # sole centre ahead of the ankle axis
SHOULDER = (0.0, 0.14, 0.24)  # shoulder pitch axis in the trunk frame (y mirrored)
UPPER_ARM = 0.18
FOREARM = 0.15        # elbow to wrist
HAND = 0.06
NECK_Z = 0.285        # neck yaw axis above the trunk origin (hip yaw level)
HEAD_PITCH_Z = 0.05   # head pitch axis above the neck yaw axis
HEAD_H = 0.16         # neck yaw axis to crown
TRUNK_BOX = (0.12, 0.22, 0.31)
TRUNK_BOX_Z = 0.115
SHOULDER_Z_ANAT = 0.26  # glenohumeral level used for the trunk CoM fraction

# Winter (2009) Table 4.1.
W = {
    "hand": (0.006, 0.506), "forearm": (0.016, 0.430), "upper_arm": (0.028, 0.436),
    "forearm_hand": (0.022, 0.682), "foot": (0.0145, 0.50), "shank": (0.0465, 0.433),
    "thigh": (0.100, 0.433), "head_neck": (0.081, 1.000), "trunk": (0.497, 0.50),
}

BRACKET = 0.05  # edge of the small servo-bracket boxes


def box_inertia(m, x, y, z):
    return (m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0)


def cyl_inertia(m, r, h):  # axis along z
    i = m * (3 * r * r + h * h) / 12.0
    return (i, i, m * r * r / 2.0)


class Link:
    def __init__(self, name, mass, com, inertia, collision=None):
        self.name, self.mass, self.com, self.inertia, self.collision = name, mass, com, inertia, collision


class Joint:
    def __init__(self, name, jtype, parent, child, xyz, axis=None, lower=0.0, upper=0.0, servo=None,
                 count=1):
        self.name, self.type, self.parent, self.child, self.xyz = name, jtype, parent, child, xyz
        self.axis, self.lower, self.upper, self.servo, self.count = axis, lower, upper, servo, count


links, joints, frames = [], [], []


def bracket(name, mass):
    links.append(Link(name, mass, (0, 0, 0), box_inertia(mass, BRACKET, BRACKET, BRACKET),
                      ("box", (BRACKET, BRACKET, BRACKET), (0, 0, 0))))


def build():
    m = lambda seg: W[seg][0] * TOTAL_MASS  # noqa: E731
    # Trunk: the table's trunk segment = trunk link + both hip yaw brackets; combined CoM at half
    # the trochanter (hip centre) to shoulder distance.
    hip_yaw_mass = 0.15
    trunk_seg = m("trunk")
    trunk_mass = trunk_seg - 2 * hip_yaw_mass
    seg_com_z = -HIP_DROP + W["trunk"][1] * (SHOULDER_Z_ANAT + HIP_DROP)
    hip_yaw_com_z = -HIP_DROP / 2
    trunk_com_z = (trunk_seg * seg_com_z - 2 * hip_yaw_mass * hip_yaw_com_z) / trunk_mass
    links.append(Link("trunk", trunk_mass, (0, 0, trunk_com_z), box_inertia(trunk_mass, *TRUNK_BOX),
                      ("box", TRUNK_BOX, (0, 0, TRUNK_BOX_Z))))
    frames.append(("imu_joint", "trunk", "imu_link", (-0.02, 0.0, 0.12)))

    for side, s in (("left", 1), ("right", -1)):
        # Hip yaw bracket (pelvis part).
        n = f"{side}_hip_yaw_link"
        links.append(Link(n, hip_yaw_mass, (0, 0, hip_yaw_com_z),
                          box_inertia(hip_yaw_mass, BRACKET, BRACKET, HIP_DROP), None))
        joints.append(Joint(f"{side}_hip_yaw", "revolute", "trunk", n, (0, s * HIP_Y, 0), (0, 0, 1),
                            -0.8, 0.8, "MX-106"))
        # Thigh segment = hip roll bracket (at the hip centre) + thigh link.
        thigh_seg = m("thigh")
        roll_mass = 0.25
        thigh_mass = thigh_seg - roll_mass
        thigh_com_z = -W["thigh"][1] * THIGH * thigh_seg / thigh_mass
        n_roll = f"{side}_hip_roll_link"
        bracket(n_roll, roll_mass)
        joints.append(Joint(f"{side}_hip_roll", "revolute", n, n_roll, (0, 0, -HIP_DROP), (1, 0, 0),
                            -0.4 if s > 0 else -0.8, 0.8 if s > 0 else 0.4, "MX-106"))
        n_thigh = f"{side}_thigh"
        links.append(Link(n_thigh, thigh_mass, (0, 0, thigh_com_z), cyl_inertia(thigh_mass, 0.04, THIGH),
                          ("cylinder", (0.04, THIGH), (0, 0, -THIGH / 2))))
        joints.append(Joint(f"{side}_hip_pitch", "revolute", n_roll, n_thigh, (0, 0, 0), (0, 1, 0),
                            -2.0, 0.8, "MX-106", 2))
        n_shank = f"{side}_shank"
        shank_mass = m("shank")
        links.append(Link(n_shank, shank_mass, (0, 0, -W["shank"][1] * SHANK),
                          cyl_inertia(shank_mass, 0.035, SHANK), ("cylinder", (0.035, SHANK), (0, 0, -SHANK / 2))))
        joints.append(Joint(f"{side}_knee", "revolute", n_thigh, n_shank, (0, 0, -THIGH), (0, 1, 0),
                            0.0, 2.5, "XM540-W270", 2))
        # Foot segment = ankle bracket (at the ankle centre) + foot link; combined CoM at the middle of
        # the sole (table: half the heel-to-toe length), half the ankle height up.
        foot_seg = m("foot")
        ankle_mass = 0.05
        foot_mass = foot_seg - ankle_mass
        n_ankle = f"{side}_ankle_link"
        bracket(n_ankle, ankle_mass)
        joints.append(Joint(f"{side}_ankle_pitch", "revolute", n_shank, n_ankle, (0, 0, -SHANK), (0, 1, 0),
                            -1.3, 1.0, "MX-106"))
        n_foot = f"{side}_foot"
        seg_com = (W["foot"][1] * FOOT[0] - (FOOT[0] / 2 - FOOT_X), 0.0, -ANKLE_H / 2)
        foot_com = tuple(c * foot_seg / foot_mass for c in seg_com)
        box_z = -ANKLE_H + FOOT[2] / 2
        links.append(Link(n_foot, foot_mass, foot_com, box_inertia(foot_mass, *FOOT),
                          ("box", FOOT, (FOOT_X, 0, box_z))))
        joints.append(Joint(f"{side}_ankle_roll", "revolute", n_ankle, n_foot, (0, 0, 0), (1, 0, 0),
                            -0.6, 0.6, "MX-106"))
        frames.append((f"{side}_sole_joint", n_foot, f"{side}_sole", (0, 0, -ANKLE_H)))

    for side, s in (("left", 1), ("right", -1)):
        ua_seg = m("upper_arm")
        sh_mass = 0.05
        ua_mass = ua_seg - sh_mass
        n_sh = f"{side}_shoulder_link"
        bracket(n_sh, sh_mass)
        joints.append(Joint(f"{side}_shoulder_pitch", "revolute", "trunk", n_sh,
                            (SHOULDER[0], s * SHOULDER[1], SHOULDER[2]), (0, 1, 0), -3.0, 3.0, "MX-64"))
        n_ua = f"{side}_upper_arm"
        links.append(Link(n_ua, ua_mass, (0, 0, -W["upper_arm"][1] * UPPER_ARM * ua_seg / ua_mass),
                          cyl_inertia(ua_mass, 0.03, UPPER_ARM), ("cylinder", (0.03, UPPER_ARM), (0, 0, -UPPER_ARM / 2))))
        joints.append(Joint(f"{side}_shoulder_roll", "revolute", n_sh, n_ua, (0, 0, 0), (1, 0, 0),
                            -0.2 if s > 0 else -2.8, 2.8 if s > 0 else 0.2, "MX-64"))
        n_fa = f"{side}_forearm"
        fa_mass = m("forearm_hand")
        fa_len = FOREARM + HAND
        links.append(Link(n_fa, fa_mass, (0, 0, -W["forearm_hand"][1] * FOREARM),
                          cyl_inertia(fa_mass, 0.025, fa_len), ("cylinder", (0.025, fa_len), (0, 0, -fa_len / 2))))
        joints.append(Joint(f"{side}_elbow", "revolute", n_ua, n_fa, (0, 0, -UPPER_ARM), (0, 1, 0),
                            -2.5, 0.0, "MX-64"))

    # Head + neck segment = neck bracket + head link; combined CoM at the ear canal, taken 0.09 m
    # above the neck yaw axis (the table's 1.000 fraction of C7-T1 to ear canal).
    hn_seg = m("head_neck")
    neck_mass = 0.1
    head_mass = hn_seg - neck_mass
    neck_com_z = 0.02
    seg_com_z = 0.09
    head_com_z = (hn_seg * seg_com_z - neck_mass * neck_com_z) / head_mass - HEAD_PITCH_Z
    links.append(Link("neck_link", neck_mass, (0, 0, neck_com_z),
                      box_inertia(neck_mass, BRACKET, BRACKET, HEAD_PITCH_Z), None))
    joints.append(Joint("neck_yaw", "revolute", "trunk", "neck_link", (0, 0, NECK_Z), (0, 0, 1),
                        -2.0, 2.0, "MX-64"))
    head_box = (0.14, 0.14, HEAD_H - HEAD_PITCH_Z)
    links.append(Link("head", head_mass, (0, 0, head_com_z), box_inertia(head_mass, *head_box),
                      ("box", head_box, (0, 0, head_box[2] / 2))))
    joints.append(Joint("head_pitch", "revolute", "neck_link", "head", (0, 0, HEAD_PITCH_Z), (0, 1, 0),
                        -0.6, 1.0, "MX-64"))


def f(v):
    return " ".join(f"{x:.9g}" if abs(x) > 1e-15 else "0" for x in v)


def urdf():
    out = ['<?xml version="1.0"?>',
           "<!-- Generated by models/generate_teensize.py; edit the generator, not this file. -->",
           "<!-- Mass distribution: Dempster via Winter (2009) Table 4.1; servos: ROBOTIS e-manual "
           "MX-106(2.0) / MX-64(2.0) / XM540-W270 at 12 V. See docs/model.md. -->",
           '<robot name="capstep_teensize">']
    for l in links:
        out.append(f'  <link name="{l.name}">')
        out.append("    <inertial>")
        out.append(f'      <origin xyz="{f(l.com)}" rpy="0 0 0"/>')
        out.append(f'      <mass value="{l.mass:.9g}"/>')
        ixx, iyy, izz = l.inertia
        out.append(f'      <inertia ixx="{ixx:.9g}" ixy="0" ixz="0" iyy="{iyy:.9g}" iyz="0" izz="{izz:.9g}"/>')
        out.append("    </inertial>")
        if l.collision:
            kind, dims, org = l.collision
            geo = (f'<box size="{f(dims)}"/>' if kind == "box"
                   else f'<cylinder radius="{dims[0]:.9g}" length="{dims[1]:.9g}"/>')
            for tag in ("visual", "collision"):
                out.append(f"    <{tag}>")
                out.append(f'      <origin xyz="{f(org)}" rpy="0 0 0"/>')
                out.append(f"      <geometry>{geo}</geometry>")
                out.append(f"    </{tag}>")
        out.append("  </link>")
    for _, _, child, _ in frames:
        out.append(f'  <link name="{child}"/>')
    for j in joints:
        torque, speed = SERVOS[j.servo]
        effort = torque * j.count
        name = j.servo if j.servo.startswith("XM") else f"{j.servo}(2.0)"
        note = f"{j.count} x {name} in parallel" if j.count > 1 else name
        out.append(f'  <joint name="{j.name}" type="revolute">  <!-- {note} -->')
        out.append(f'    <parent link="{j.parent}"/>')
        out.append(f'    <child link="{j.child}"/>')
        out.append(f'    <origin xyz="{f(j.xyz)}" rpy="0 0 0"/>')
        out.append(f'    <axis xyz="{f(j.axis)}"/>')
        out.append(f'    <limit lower="{j.lower:.9g}" upper="{j.upper:.9g}" effort="{effort:.9g}" '
                   f'velocity="{speed:.9g}"/>')
        out.append("  </joint>")
    for name, parent, child, xyz in frames:
        out.append(f'  <joint name="{name}" type="fixed">')
        out.append(f'    <parent link="{parent}"/>')
        out.append(f'    <child link="{child}"/>')
        out.append(f'    <origin xyz="{f(xyz)}" rpy="0 0 0"/>')
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


def summary():
    # Zero pose: all joint origins are pure translations, so link positions add up.
    pos = {"trunk": (0.0, 0.0, 0.0)}
    for j in joints:
        p = pos[j.parent]
        pos[j.child] = tuple(a + b for a, b in zip(p, j.xyz))
    for _, parent, child, xyz in frames:
        pos[child] = tuple(a + b for a, b in zip(pos[parent], xyz))
    total = sum(l.mass for l in links)
    com = [sum(l.mass * (pos[l.name][i] + l.com[i]) for l in links) / total for i in range(3)]
    sole_z = pos["left_sole"][2]
    print(f"total_mass_kg {total:.9f}")
    print(f"zero_pose_com_in_trunk_m {com[0]:.9f} {com[1]:.9f} {com[2]:.9f}")
    print(f"zero_pose_com_height_above_sole_m {com[2] - sole_z:.9f}")
    print(f"height_sole_to_crown_m {NECK_Z + HEAD_H - sole_z:.9f}")


if __name__ == "__main__":
    build()
    if "--summary" in sys.argv[1:]:
        summary()
    else:
        sys.stdout.write(urdf())
