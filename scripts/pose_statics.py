#!/usr/bin/env python3
"""Sagittal statics of a symmetric pose standing on flat feet, from models/generate_teensize.py's
links (python3 standard library only): for designing get-ups and crouches (docs/motions.md).

  python3 scripts/pose_statics.py HIP KNEE ANKLE [SHOULDER_PITCH]     (degrees, both sides)
  python3 scripts/pose_statics.py --family     the most centred balanced pose per 10 deg of lean

Prints the trunk's forward lean (-(hip + knee + ankle)), the CoM ahead of the ankle axis (the sole
spans -0.09 .. +0.13 m: heel .. toe), the heights of the hip and shoulder axes above the sole, and
the gravity torque each knee, hip and ankle pitch joint must hold with the robot on its feet alone
(N m per side; compare the URDF effort: 16.8 at hip pitch, 21.2 at the knee (2 x XM540-W270),
8.4 at the ankle). Only pitch joints are honoured (rolls and yaws at zero): a planar model, not the
simulation.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "models"))
import generate_teensize as gen  # noqa: E402

gen.build()
LINKS = {link.name: link for link in gen.links}
HEEL_M, TOE_M = -(gen.FOOT[0] / 2 - gen.FOOT_X), gen.FOOT[0] / 2 + gen.FOOT_X


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return ((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c))


def mul(A, B):
    return tuple(tuple(sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def apply(A, v):
    return tuple(sum(A[i][k] * v[k] for k in range(3)) for i in range(3))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def poses_in_trunk(q_deg):
    """X_trunk_link of every link (rotation, origin) for joint angles by name (degrees)."""
    pose = {"trunk": (((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0)), (0.0, 0.0, 0.0))}
    for j in gen.joints:
        R, p = pose[j.parent]
        Rj = rot_y(math.radians(q_deg.get(j.name, 0.0))) if j.axis == (0, 1, 0) else pose["trunk"][0]
        pose[j.child] = (mul(R, Rj), add(p, apply(R, j.xyz)))
    for _, parent, child, xyz in gen.frames:
        R, p = pose[parent]
        pose[child] = (R, add(p, apply(R, xyz)))
    return pose


def statics(hip, knee, ankle, shoulder_pitch=0.0):
    q = {}
    for side in ("left", "right"):
        q.update({f"{side}_hip_pitch": hip, f"{side}_knee": knee, f"{side}_ankle_pitch": ankle,
                  f"{side}_shoulder_pitch": shoulder_pitch})
    pose = poses_in_trunk(q)
    R_sole, p_sole = pose["left_sole"]
    R_inv = tuple(tuple(R_sole[j][i] for j in range(3)) for i in range(3))

    def in_sole(p):
        return apply(R_inv, tuple(a - b for a, b in zip(p, p_sole)))

    mass = sum(link.mass for link in LINKS.values())
    com = [0.0, 0.0, 0.0]
    for name, link in LINKS.items():
        R, p = pose[name]
        c = in_sole(add(p, apply(R, link.com)))
        com = [x + link.mass * y / mass for x, y in zip(com, c)]
    ankle_x = in_sole(pose["left_ankle_link"][1])[0]

    def gravity_torque(below, about_link):
        """Half the moment of the links not in `below` about about_link's axis (one side)."""
        x0 = in_sole(pose[about_link][1])[0]
        m = 0.0
        for name, link in LINKS.items():
            if any(name.endswith(b) for b in below):
                continue
            R, p = pose[name]
            m += link.mass * 9.81 * (in_sole(add(p, apply(R, link.com)))[0] - x0)
        return abs(m) / 2.0

    foot = ("_foot", "_ankle_link")
    return {"lean_deg": -(hip + knee + ankle), "com_ahead_of_ankle_m": com[0] - ankle_x,
            "hip_z_m": in_sole(pose["left_hip_roll_link"][1])[2],
            "shoulder_z_m": in_sole(pose["left_shoulder_link"][1])[2],
            "ankle_nm": gravity_torque(foot, "left_ankle_link"),
            "knee_nm": gravity_torque(foot + ("_shank",), "left_shank"),
            "hip_nm": gravity_torque(foot + ("_shank", "_thigh", "_hip_roll_link", "_hip_yaw_link"),
                                     "left_thigh")}


def show(r):
    inside = HEEL_M < r["com_ahead_of_ankle_m"] < TOE_M
    print(f"lean {r['lean_deg']:5.0f} deg  CoM {r['com_ahead_of_ankle_m']:+.3f} m ahead of the ankle "
          f"({'over' if inside else 'off'} the sole {HEEL_M:+.2f}..{TOE_M:+.2f})  hip z "
          f"{r['hip_z_m']:.3f} m  shoulder z {r['shoulder_z_m']:.3f} m  torque per side: knee "
          f"{r['knee_nm']:.1f}, hip {r['hip_nm']:.1f}, ankle {r['ankle_nm']:.1f} N m")


if __name__ == "__main__":
    if sys.argv[1:] == ["--family"]:
        best = {}
        for hip in range(-114, 46, 3):
            for knee in range(0, 144, 4):
                for ankle in range(-74, 58, 3):
                    r = statics(hip, knee, ankle, -90.0)
                    if r["lean_deg"] % 10 or r["hip_z_m"] < 0.15:
                        continue
                    score = abs(r["com_ahead_of_ankle_m"] - 0.01)
                    if r["lean_deg"] not in best or score < best[r["lean_deg"]][0]:
                        best[r["lean_deg"]] = (score, (hip, knee, ankle), r)
        for lean in sorted(best):
            print("hip %4d knee %4d ankle %4d: " % best[lean][1], end="")
            show(best[lean][2])
    elif len(sys.argv) in (4, 5):
        show(statics(*[float(a) for a in sys.argv[1:]]))
    else:
        sys.exit(__doc__)
