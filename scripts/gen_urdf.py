"""Writes assets/nao_v33.urdf from the published Nao V3.3 numbers (NAO_FACTS.md §1-§5):
link offsets [AL-L33], joint axes and limits [AL-J33]/[ROS33], masses [AL-M33], camera poses
[AL-VID], hand/finger frames [ROS33 nao_fingers.xacro], thumb tip = Table 2.3 of the thesis.
Collision shapes are primitives sized like the real links. Run: python3 scripts/gen_urdf.py"""

from pathlib import Path

PI2 = 1.5707963267948966
out = []


def shape_inertia(mass, box=None, cyl=None):
    """Principal moments (about the CoM, link axes) of a uniform solid filling the link's
    collision shape: a box, a cylinder lying along the link's x axis (rpy 0, pi/2, 0), or, for
    links without a shape (joint housings), a 20 mm-radius sphere. Used where [AL-M33]'s
    tensors are not in NAO_FACTS.md."""
    if box:
        _, (a, b, c) = box
        return (mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12)
    if cyl:
        _, rpy, r, l = cyl
        assert abs(rpy[1] - PI2) < 1e-9 and rpy[0] == 0 and rpy[2] == 0, "cylinders lie along x"
        across = mass * (3 * r * r + l * l) / 12
        return (mass * r * r / 2, across, across)
    return (0.4 * mass * 0.02 ** 2,) * 3


def link(name, mass=None, com=(0, 0, 0), inertia=None, box=None, cyl=None, colour="white"):
    s = f'  <link name="{name}">\n'
    if mass:
        ixx, iyy, izz = inertia or shape_inertia(mass, box, cyl)
        s += (f'    <inertial><origin xyz="{com[0]} {com[1]} {com[2]}" rpy="0 0 0"/><mass value="{mass}"/>'
              f'<inertia ixx="{ixx:.3e}" ixy="0" ixz="0" iyy="{iyy:.3e}" iyz="0" izz="{izz:.3e}"/></inertial>\n')
    for kind in ("visual", "collision"):
        if box:
            (x, y, z), size = box
            s += (f'    <{kind}><origin xyz="{x} {y} {z}" rpy="0 0 0"/><geometry><box size="{size[0]} {size[1]} {size[2]}"/></geometry>'
                  + (f'<material name="{colour}"/>' if kind == "visual" else "") + f'</{kind}>\n')
        if cyl:
            (x, y, z), rpy, r, l = cyl
            s += (f'    <{kind}><origin xyz="{x} {y} {z}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/><geometry><cylinder radius="{r}" length="{l}"/></geometry>'
                  + (f'<material name="{colour}"/>' if kind == "visual" else "") + f'</{kind}>\n')
    s += '  </link>\n'
    out.append(s)


def joint(name, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, limits=None, mimic=None, effort=1.5, velocity=8.0):
    kind = "fixed" if axis is None else "revolute"
    s = f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/><child link="{child}"/>\n'
    s += f'    <origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>\n'
    if axis is not None:
        s += f'    <axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>\n'
        s += f'    <limit lower="{limits[0]}" upper="{limits[1]}" effort="{effort}" velocity="{velocity}"/>\n'
    if mimic:
        s += f'    <mimic joint="{mimic}" multiplier="1" offset="0"/>\n'
    s += '  </joint>\n'
    out.append(s)


# torso (mass and CoM [AL-M33]); box sized like B-Human's UpperBody 90 x 130 x 160 mm
link("torso", 1.03948, (-0.00415, 0, 0.04258), (0.0030827, 0.0028, 0.0014), box=((-0.01, 0, 0.04), (0.09, 0.13, 0.16)))
joint("HeadYaw", "torso", "Neck", (0, 0, 0.1265), axis=(0, 0, 1), limits=(-2.0857, 2.0857), velocity=8.26797)
link("Neck", 0.0593)
joint("HeadPitch", "Neck", "Head", axis=(0, 1, 0), limits=(-0.6720, 0.5149), velocity=7.19407)
link("Head", 0.52065, (0, 0, 0.05), box=((0.0, 0, 0.055), (0.085, 0.13, 0.115)))
joint("CameraTop_joint", "Head", "CameraTop_frame", (0.0539, 0, 0.0679), (0, 0, 0))
link("CameraTop_frame")
joint("CameraBottom_joint", "Head", "CameraBottom_frame", (0.0488, 0, 0.02381), (0, 0.6981, 0))
link("CameraBottom_frame")

for side, s in (("R", -1), ("L", 1)):
    p = side.lower()
    joint(f"{side}ShoulderPitch", "torso", f"{side}Shoulder", (0, s * 0.098, 0.100), axis=(0, 1, 0), limits=(-2.0857, 2.0857), velocity=8.26797)
    link(f"{side}Shoulder", 0.06996)
    roll = (-1.3265, 0.3142) if side == "R" else (-0.3142, 1.3265)
    joint(f"{side}ShoulderRoll", f"{side}Shoulder", f"{side}Bicep", axis=(0, 0, 1), limits=roll, velocity=7.19407)
    link(f"{side}Bicep", 0.12309, (0.02, 0, 0), cyl=((0.05, 0, 0), (0, PI2, 0), 0.025, 0.09))
    joint(f"{side}ElbowYaw", f"{side}Bicep", f"{side}Elbow", (0.105, s * 0.015, 0), axis=(1, 0, 0), limits=(-2.0857, 2.0857), velocity=8.26797)
    link(f"{side}Elbow", 0.05971)
    eroll = (0.0349, 1.5446) if side == "R" else (-1.5446, -0.0349)
    joint(f"{side}ElbowRoll", f"{side}Elbow", f"{side}ForeArm", axis=(0, 0, 1), limits=eroll, velocity=7.19407)
    link(f"{side}ForeArm", 0.07724, (0.025, 0, 0), cyl=((0.028, 0, 0), (0, PI2, 0), 0.022, 0.056))
    joint(f"{side}WristYaw", f"{side}ForeArm", f"{p}_wrist", (0.05595, 0, 0), axis=(1, 0, 0), limits=(-1.8238, 1.8238), velocity=24.6229)
    # hand: the ROS cylinder fallback r = 15 mm, L = 58 mm along x, centred 29 mm ahead
    link(f"{p}_wrist", 0.16653, (0.03, 0, -0.01), cyl=((0.029, 0, -0.006), (0, PI2, 0), 0.018, 0.058))
    joint(f"{side}Hand_frame_joint", f"{p}_wrist", f"{p}_gripper", (0.05775, 0, -0.01231))
    link(f"{p}_gripper")
    # fingers: one link sized like the two fingers, straight at {side}Hand = 1 (open) and curled
    # 1 rad towards the palm at 0 (closed) [ROS33 nao_fingers.xacro]: rotY(1 - q)
    joint(f"{side}Hand", f"{p}_wrist", f"{p}_fingers", (0.06907, 0, -0.00304), (0, 1.0, 0), axis=(0, -1, 0), limits=(0.0, 1.0), velocity=8.33, effort=0.292)
    link(f"{p}_fingers", 0.01, (0.02, 0, 0), box=((0.02, 0, -0.005), (0.043, 0.035, 0.012)))
    joint(f"{side}Thumb_joint", f"{p}_wrist", f"{p}_thumb", (0.04895, 0, -0.02638))
    link(f"{p}_thumb", 0.005, (0.0, 0, -0.01), box=((0.0, 0, -0.012), (0.012, 0.012, 0.029)))
    if side == "R":
        # thumb tip: Table 2.3's D^H in the hand frame (r_gripper)
        joint("RThumbTip_joint", "r_gripper", "r_thumb_tip", (0.00295, -0.00305, -0.04205))
        link("r_thumb_tip")

for side, s in (("L", 1), ("R", -1)):
    p = side.lower()
    axis = (0, 0.707106781, -0.707106781) if side == "L" else (0, 0.707106781, 0.707106781)
    joint(f"{side}HipYawPitch", "torso", f"{side}Pelvis", (0, s * 0.050, -0.085), axis=axis, limits=(-1.145303, 0.740810),
          mimic=None if side == "L" else "LHipYawPitch", velocity=4.16174, effort=3.348)
    link(f"{side}Pelvis", 0.07117)
    hr = (-0.379472, 0.790477) if side == "L" else (-0.790477, 0.379472)
    joint(f"{side}HipRoll", f"{side}Pelvis", f"{side}Hip", axis=(1, 0, 0), limits=hr, velocity=4.16174, effort=3.348)
    link(f"{side}Hip", 0.1353)
    joint(f"{side}HipPitch", f"{side}Hip", f"{side}Thigh", axis=(0, 1, 0), limits=(-1.535889, 0.484090), velocity=6.40239, effort=3.023)
    link(f"{side}Thigh", 0.39798, (0.00131, s * 0.00201, -0.05386), box=((0, 0, -0.05), (0.052, 0.067, 0.1)))
    kn = (-0.092346, 2.112528) if side == "L" else (-0.103083, 2.120198)
    joint(f"{side}KneePitch", f"{side}Thigh", f"{side}Tibia", (0, 0, -0.100), axis=(0, 1, 0), limits=kn, velocity=6.40239, effort=3.023)
    link(f"{side}Tibia", 0.29159, (0.00422, s * 0.00252, -0.04868), box=((0, 0, -0.05), (0.08, 0.063, 0.1)))
    ap = (-1.189516, 0.922747) if side == "L" else (-1.186448, 0.932056)
    joint(f"{side}AnklePitch", f"{side}Tibia", f"{side}AnklePitch_link", (0, 0, -0.1029), axis=(0, 1, 0), limits=ap, velocity=6.40239, effort=3.023)
    link(f"{side}AnklePitch_link", 0.13892)
    ar = (-0.397880, 0.769001) if side == "L" else (-0.768992, 0.397935)
    joint(f"{side}AnkleRoll", f"{side}AnklePitch_link", f"{p}_ankle", axis=(1, 0, 0), limits=ar, velocity=4.16174, effort=3.348)
    # foot: x -47..+110 mm, y -38..+50 mm (outer side) [CLIP], 30 mm thick
    link(f"{p}_ankle", 0.16175, (0.02, 0, -0.03), box=((0.0315, s * 0.006, -0.03019), (0.157, 0.088, 0.03)))
    joint(f"{side}Sole_joint", f"{p}_ankle", f"{p}_sole", (0, 0, -0.04519))
    link(f"{p}_sole")

text = ('<?xml version="1.0"?>\n<!-- Nao H25 V3.3, written by scripts/gen_urdf.py from NAO_FACTS.md; see assets/README.md -->\n'
        '<robot name="nao_v33">\n  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>\n' + "".join(out) + '</robot>\n')
Path(__file__).resolve().parent.parent.joinpath("assets", "nao_v33.urdf").write_text(text)
print("wrote assets/nao_v33.urdf")
