"""Writes the model files in models/ from the numbers they are built on.

panda_arm.urdf, from Franka's published numbers.

Kinematics: Franka's modified (Craig) DH table. Row i places link i in link i-1 as
RotX(alpha) * TransX(a) * RotZ(q_i) * TransZ(d), so the fixed part of each URDF joint
is RotX(alpha) * Trans(a, 0, 0) * Trans(0, 0, d) and the joint axis is z.
Limits: Franka's datasheet (position, velocity, effort). Inertials: the dynamic
identification of Gaz et al. (RA-L 2019), as published in franka_description.
Drives: each joint's reflected inertia (rotor inertia times the gear ratio squared), the
values Franka gives for the FR3 (in Drake's franka_description), as Drake's rotor
inertia with a gear ratio of 1; without it the light wrist links spin up on an impact
as no geared joint does.
Geometry: capsules and cylinders that trace the Panda's links, in white and grey.

basket.sdf: the 7.5 cm catching basket (a ring of boxes, since SceneGraph has no tube).
basket_sprung.sdf: the same cup on a sprung rail (ours; robot.basket_mount).
basket_padded.sdf, basket_sprung_padded.sdf: those cups, deeper by a memory-foam pad
on their bottom (ours; robot.basket_mount.pad, drake_catch/world/foam_pad.py).

Run `.venv/bin/python -m drake_catch.world.model_files` (it imports drake_catch for the pad's
model) after changing a number here.
"""

from __future__ import annotations

import math

from drake_catch.assets import shipped_file
from drake_catch.franka_limits import JOINT_VELOCITY_LIMITS_RAD_S
from drake_catch.world.foam_pad import MEMORY_FOAM, FoamPadModel

# (a, d, alpha) per joint, Franka's DH table (Craig convention); then the flange.
DH = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -math.pi / 2),
    (0.0, 0.316, math.pi / 2),
    (0.0825, 0.0, math.pi / 2),
    (-0.0825, 0.384, -math.pi / 2),
    (0.0, 0.0, math.pi / 2),
    (0.088, 0.0, math.pi / 2),
]
FLANGE = (0.0, 0.107, 0.0)
Q_MIN = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
Q_MAX = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
V_MAX = list(map(float, JOINT_VELOCITY_LIMITS_RAD_S))
TAU_MAX = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
# Reflected inertia of each joint's drive [kg m^2] (Franka's FR3 figures: axes 1-2,
# 3-4 and 5-7 share a drive size; none is published for the Panda, whose drives and
# torque limits are the same sizes).
REFLECTED_INERTIA_KG_M2 = [0.605721456, 0.605721456, 0.462474144, 0.462474144,
                           0.205544064, 0.205544064, 0.205544064]

# Gaz et al. 2019: mass [kg], centre of mass [m], inertia about it [kg m^2]
# as (ixx, ixy, ixz, iyy, iyz, izz), in the link frame.
INERTIALS = [
    (0.629769, (-0.041018, -0.00014, 0.049974),
     (0.00315, 8.2904e-07, 0.00015, 0.00388, 8.2299e-06, 0.004285)),
    (4.970684, (0.003875, 0.002081, -0.04762),
     (0.70337, -0.000139, 0.006772, 0.70661, 0.019169, 0.009117)),
    (0.646926, (-0.003141, -0.02872, 0.003495),
     (0.007962, -0.003925, 0.010254, 0.02811, 0.000704, 0.025995)),
    (3.228604, (0.027518, 0.039252, -0.066502),
     (0.037242, -0.004761, -0.011396, 0.036155, -0.012805, 0.01083)),
    (3.587895, (-0.05317, 0.104419, 0.027454),
     (0.025853, 0.007796, -0.001332, 0.019552, 0.008641, 0.028323)),
    (1.225946, (-0.011953, 0.041065, -0.038437),
     (0.035549, -0.002117, -0.004037, 0.029474, 0.000229, 0.008627)),
    (1.666555, (0.060149, -0.014117, -0.010517),
     (0.001964, 0.000109, -0.001158, 0.004354, 0.000341, 0.005433)),
    (0.735522, (0.010517, -0.004252, 0.061597),
     (0.012516, -0.000428, -0.001196, 0.010027, -0.000741, 0.004815)),
]

WHITE = "0.94 0.94 0.93 1"
GREY = "0.35 0.36 0.38 1"

# Shapes per link, in the link's own frame:
#   ("cyl", radius, length, xyz, rpy, colour) or ("cap", radius, p_start, p_end, colour).
HALF_PI = math.pi / 2
SHAPES: dict[int, list[tuple]] = {
    0: [("cyl", 0.065, 0.14, (0, 0, 0.07), (0, 0, 0), WHITE),
        ("cap", 0.055, (-0.12, 0, 0.06), (-0.03, 0, 0.06), WHITE)],
    1: [("cap", 0.06, (0, 0, -0.19), (0, 0, -0.06), WHITE),
        ("cyl", 0.062, 0.13, (0, 0, 0), (HALF_PI, 0, 0), GREY)],
    2: [("cap", 0.06, (0, -0.02, 0), (0, -0.20, 0), WHITE)],
    3: [("cap", 0.055, (0, 0, -0.13), (0, 0, -0.04), WHITE),
        ("cyl", 0.056, 0.12, (0.0825, 0, 0), (HALF_PI, 0, 0), GREY)],
    4: [("cap", 0.055, (0, 0.02, 0), (-0.0825, 0.10, 0), WHITE)],
    5: [("cap", 0.05, (0, 0, -0.27), (0, 0, -0.07), WHITE),
        ("cap", 0.035, (0, 0.07, -0.1), (0, 0.07, -0.01), WHITE),
        ("cyl", 0.052, 0.11, (0, 0, 0), (HALF_PI, 0, 0), GREY)],
    6: [("cap", 0.045, (0.01, 0, 0), (0.07, 0, 0), WHITE),
        ("cyl", 0.05, 0.10, (0, 0, 0), (0, 0, 0), GREY)],
    7: [("cyl", 0.045, 0.12, (0, 0, 0.03), (0, 0, 0), WHITE),
        ("cyl", 0.035, 0.02, (0, 0, 0.097), (0, 0, 0), GREY)],
    8: [],
}


def _fmt(values) -> str:
    return " ".join(f"{v:.10g}" for v in values)


def _shape_xml(tag: str, shape: tuple, index: int, link: int) -> str:
    if shape[0] == "cyl":
        _, radius, length, xyz, rpy, colour = shape
        geometry = f'<cylinder radius="{radius}" length="{length}"/>'
    else:
        _, radius, p0, p1, colour = shape
        delta = [b - a for a, b in zip(p0, p1, strict=True)]
        length = math.sqrt(sum(d * d for d in delta))
        xyz = [(a + b) / 2 for a, b in zip(p0, p1, strict=True)]
        # Point the capsule's z axis along p0 -> p1: pitch then yaw.
        yaw = math.atan2(delta[1], delta[0])
        pitch = math.atan2(math.hypot(delta[0], delta[1]), delta[2])
        rpy = (0.0, pitch, yaw)
        geometry = f'<capsule radius="{radius}" length="{length:.10g}"/>'
    material = ""
    if tag == "visual":
        name = "white" if colour == WHITE else "grey"
        material = f'<material name="panda_{name}"><color rgba="{colour}"/></material>'
    return (
        f'    <{tag} name="panda_link{link}_{tag}_{index}">\n'
        f'      <origin xyz="{_fmt(xyz)}" rpy="{_fmt(rpy)}"/>\n'
        f"      <geometry>{geometry}</geometry>{material}\n"
        f"    </{tag}>\n"
    )


def _link_xml(link: int) -> str:
    body = ""
    if link < len(INERTIALS):
        mass, com, (ixx, ixy, ixz, iyy, iyz, izz) = INERTIALS[link]
        body += (
            "    <inertial>\n"
            f'      <origin xyz="{_fmt(com)}" rpy="0 0 0"/>\n'
            f'      <mass value="{mass}"/>\n'
            f'      <inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" '
            f'iyz="{iyz}" izz="{izz}"/>\n'
            "    </inertial>\n"
        )
    for index, shape in enumerate(SHAPES[link]):
        body += _shape_xml("visual", shape, index, link)
        body += _shape_xml("collision", shape, index, link)
    return f'  <link name="panda_link{link}">\n{body}  </link>\n'


def _joint_origin(a: float, d: float, alpha: float) -> str:
    xyz = (a, -d * math.sin(alpha), d * math.cos(alpha))
    xyz = tuple(0.0 if abs(v) < 1e-12 else v for v in xyz)
    return f'    <origin xyz="{_fmt(xyz)}" rpy="{_fmt((alpha, 0, 0))}"/>\n'


def make_urdf() -> str:
    out = ['<?xml version="1.0"?>\n',
           "<!-- Generated by drake_catch/world/model_files.py; edit that file. -->\n",
           '<robot name="panda" xmlns:drake="http://drake.mit.edu">\n']
    for link in range(9):
        out.append(_link_xml(link))
    for i, (a, d, alpha) in enumerate(DH):
        out.append(
            f'  <joint name="panda_joint{i + 1}" type="revolute">\n'
            f'    <parent link="panda_link{i}"/>\n    <child link="panda_link{i + 1}"/>\n'
            + _joint_origin(a, d, alpha)
            + '    <axis xyz="0 0 1"/>\n'
            f'    <limit lower="{Q_MIN[i]}" upper="{Q_MAX[i]}" velocity="{V_MAX[i]}" '
            f'effort="{TAU_MAX[i]}"/>\n'
            "  </joint>\n"
            f'  <transmission name="panda_transmission{i + 1}">\n'
            "    <type>transmission_interface/SimpleTransmission</type>\n"
            f'    <joint name="panda_joint{i + 1}">'
            "<hardwareInterface>EffortJointInterface</hardwareInterface></joint>\n"
            f'    <actuator name="panda_motor{i + 1}">'
            f'<drake:rotor_inertia value="{REFLECTED_INERTIA_KG_M2[i]}"/>'
            '<drake:gear_ratio value="1"/></actuator>\n'
            "  </transmission>\n"
        )
    out.append(
        '  <joint name="panda_joint8" type="fixed">\n'
        '    <parent link="panda_link7"/>\n    <child link="panda_link8"/>\n'
        + _joint_origin(*FLANGE)
        + "  </joint>\n"
    )
    out.append("</robot>\n")
    return "".join(out)


# The basket: inner radius 7.5 cm (the paper). Walls 1.5 cm and a 2 cm bottom, so a
# body at 10 m/s (1 cm per 1 ms step) cannot cross a wall in one step.
# Contact: a rigid shell. Its stiffness only bounds the pair's (Drake combines the two
# geometries' in series) and it dissipates nothing: the thrown object's own
# dissipation sets the pair's rebound (drake_catch/world/plush_contact.py for Piglet).
# It sits on an L-bracket: the cup's axis is perpendicular to the flange axis (along
# the flange's x). The Panda's wrist points forward-down in its comfortable postures,
# so the bracket turns the opening up toward the thrower without a wrist at its limit.
BASKET_INNER_RADIUS_M = 0.075
BASKET_WALL_M = 0.015
BASKET_BOTTOM_M = 0.02
BASKET_RIM_HEIGHT_M = 0.10
# Height of the cup's axis above the flange face, along the flange axis [m].
BASKET_AXIS_OFFSET_M = 0.10
BASKET_SEGMENTS = 20
BASKET_MASS_KG = 0.3
BASKET_COLOUR = "0.16 0.17 0.2 1"
BRACKET_COLOUR = "0.35 0.36 0.38 1"


def _proximity(stiffness: str = "20000", dissipation: str = "0") -> str:
    """The cup's contact properties: the rigid shell's unless given (the pad's)."""
    return f"""        <drake:proximity_properties>
          <drake:point_contact_stiffness>{stiffness}</drake:point_contact_stiffness>
          <drake:hunt_crossley_dissipation>{dissipation}</drake:hunt_crossley_dissipation>
          <drake:relaxation_time>0.02</drake:relaxation_time>
          <drake:mu_dynamic>0.9</drake:mu_dynamic>
          <drake:mu_static>1.0</drake:mu_static>
        </drake:proximity_properties>"""


BASKET_CONTACT = _proximity()


def _sdf_shape(name: str, pose: tuple, geometry: str, colour: str) -> str:
    pose_text = _fmt(pose)
    return (
        f'      <visual name="{name}_visual"><pose>{pose_text}</pose>'
        f"<geometry>{geometry}</geometry>"
        f"<material><diffuse>{colour}</diffuse></material></visual>\n"
        f'      <collision name="{name}_collision"><pose>{pose_text}</pose>'
        f"<geometry>{geometry}</geometry>\n{BASKET_CONTACT}\n      </collision>\n"
    )


# The padded cups (ours): a memory-foam pad fills the cup's bottom and the wall is taller
# by its thickness, so the free depth above the pad is the bare cup's. The pad is its
# own link welded to the cup (Drake filters contact between welded bodies); its
# collision cylinder reaches down through the cup's bottom, so point contact meets the
# shell's stiff contact too once an object has pressed through the whole pad.
PAD = MEMORY_FOAM
PAD_COLOUR = "0.55 0.56 0.6 1"


def _rim_height_m(pad: FoamPadModel | None) -> float:
    return BASKET_RIM_HEIGHT_M + (pad.thickness_m if pad else 0.0)


def _pad_link(cup_link: str, pad: FoamPadModel) -> str:
    """The pad as a link welded to `cup_link`, with the foam's contact properties."""
    zc = BASKET_AXIS_OFFSET_M
    r, t, m = pad.radius_m, pad.thickness_m, pad.mass_kg
    contact = _proximity(f"{pad.stiffness_n_m:.6g}", f"{pad.dissipation_s_m:.6g}")
    collision_length = t + BASKET_BOTTOM_M
    i_across = m * (3 * r**2 + t**2) / 12
    return (
        '    <link name="basket_pad">\n'
        f"      <inertial><pose>{BASKET_BOTTOM_M + t / 2:.4f} 0 {zc} 0 0 0</pose>"
        f"<mass>{m:.6g}</mass><inertia><ixx>{m * r**2 / 2:.6g}</ixx>"
        f"<iyy>{i_across:.6g}</iyy><izz>{i_across:.6g}</izz>"
        "<ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>\n"
        f'      <visual name="pad_visual"><pose>{BASKET_BOTTOM_M + t / 2:.4f} 0 {zc} 0 '
        f"{HALF_PI:.9f} 0</pose><geometry><cylinder><radius>{r}</radius><length>{t}</length>"
        f"</cylinder></geometry><material><diffuse>{PAD_COLOUR}</diffuse></material></visual>\n"
        f'      <collision name="pad_collision"><pose>{collision_length / 2:.4f} 0 {zc} 0 '
        f"{HALF_PI:.9f} 0</pose><geometry><cylinder><radius>{r}</radius>"
        f"<length>{collision_length:.4f}</length></cylinder></geometry>\n{contact}\n"
        "      </collision>\n"
        "    </link>\n"
        '    <joint name="basket_pad_weld" type="fixed">\n'
        f"      <parent>{cup_link}</parent><child>basket_pad</child>\n"
        "    </joint>\n"
    )


def _bracket_shapes(stem_back_m: float = 0.0) -> list[str]:
    """The L-bracket's stem on the flange, `stem_back_m` behind the cup's bottom."""
    stem_height = BASKET_AXIS_OFFSET_M + 0.02
    return [_sdf_shape("bracket", (-0.015 - stem_back_m, 0, stem_height / 2, 0, 0, 0),
                       f"<box><size>0.03 0.05 {stem_height}</size></box>", BRACKET_COLOUR)]


def _cup_shapes(rim_height_m: float) -> list[str]:
    """The cup: its bottom against the bracket, a ring of boxes as its wall."""
    outer = BASKET_INNER_RADIUS_M + BASKET_WALL_M
    zc = BASKET_AXIS_OFFSET_M
    shapes = [_sdf_shape("bottom", (BASKET_BOTTOM_M / 2, 0, zc, 0, math.pi / 2, 0),
                         f"<cylinder><radius>{outer}</radius><length>{BASKET_BOTTOM_M}</length>"
                         "</cylinder>", BASKET_COLOUR)]
    ring_radius = BASKET_INNER_RADIUS_M + BASKET_WALL_M / 2
    # Tangential width with 10 % overlap, so the ring has no gaps.
    width = 2 * math.pi * outer / BASKET_SEGMENTS * 1.1
    x_mid = BASKET_BOTTOM_M + rim_height_m / 2
    for k in range(BASKET_SEGMENTS):
        angle = 2 * math.pi * k / BASKET_SEGMENTS
        pose = (x_mid, ring_radius * math.cos(angle), zc + ring_radius * math.sin(angle),
                angle - math.pi / 2, 0, 0)
        box = f"<box><size>{rim_height_m:.10g} {width:.5f} {BASKET_WALL_M}</size></box>"
        shapes.append(_sdf_shape(f"rim_{k:02d}", pose, box, BASKET_COLOUR))
    return shapes


def _cup_inertial(mass_kg: float, rim_height_m: float) -> str:
    """A thin-walled cup of this mass and the basket's size, about its centre."""
    outer = BASKET_INNER_RADIUS_M + BASKET_WALL_M
    rim_top = BASKET_BOTTOM_M + rim_height_m
    i_axis = mass_kg * outer**2
    i_across = mass_kg * (outer**2 / 2 + rim_top**2 / 12)
    return (f"      <inertial><pose>{rim_top / 2:.4f} 0 {BASKET_AXIS_OFFSET_M} 0 0 0</pose>"
            f"<mass>{mass_kg}</mass><inertia><ixx>{i_axis:.6g}</ixx><iyy>{i_across:.6g}</iyy>"
            f"<izz>{i_across:.6g}</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>\n")


def _basket_center_frame(rim_height_m: float) -> str:
    rim_top = BASKET_BOTTOM_M + rim_height_m
    return ("    <!-- The centre of the basket's opening: the point the controller steers\n"
            "         onto the interception point. Its z axis is the cup's axis. -->\n"
            f'    <frame name="basket_center" attached_to="basket">'
            f"<pose>{rim_top:.4f} 0 {BASKET_AXIS_OFFSET_M} 0 {math.pi / 2:.10f} 0</pose></frame>\n")


_SDF_HEAD = ('<?xml version="1.0"?>\n'
             "<!-- Generated by drake_catch/world/model_files.py; edit that file. -->\n"
             '<sdf version="1.9">\n')


def make_basket_sdf(pad: FoamPadModel | None = None) -> str:
    """The rigid basket: bracket and cup one link, welded to the flange (and the pad)."""
    rim = _rim_height_m(pad)
    return (
        _SDF_HEAD + '  <model name="basket">\n'
        "    <!-- The link frame is the flange's (panda_link8). -->\n"
        '    <link name="basket">\n'
        + _cup_inertial(BASKET_MASS_KG, rim)
        + "".join(_bracket_shapes() + _cup_shapes(rim))
        + "    </link>\n"
        + (_pad_link("basket", pad) if pad else "")
        + _basket_center_frame(rim)
        + "  </model>\n</sdf>\n"
    )


# The sprung basket (ours, `robot.basket_mount: sprung`): the same cup on a carriage
# that slides along the cup's axis on a rail behind it, pressed against a stop by a
# preloaded spring, with a damper; the cup floats on the carriage across the axis on
# springs and dampers (a planar joint added in code). The bracket's stem sits a stroke
# further back. Limits, springs and dampers: drake_catch/world/basket_mount.py, from
# the scenario.
SPRUNG_CARRIAGE_MASS_KG = 0.05
SPRUNG_CUP_MASS_KG = 0.15
SPRUNG_STROKE_M = 0.08


def _small_inertial(mass_kg: float, x_m: float, z_m: float) -> str:
    return (f"      <inertial><pose>{x_m:.4f} 0 {z_m:.4f} 0 0 0</pose><mass>{mass_kg:.3g}</mass>"
            "<inertia><ixx>1e-5</ixx><iyy>1e-5</iyy><izz>1e-5</izz>"
            "<ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>\n")


def make_sprung_basket_sdf(pad: FoamPadModel | None = None) -> str:
    """Bracket (link `basket`, welded to the flange), carriage on the rail, cup (and pad)."""
    rim = _rim_height_m(pad)
    bracket_mass = BASKET_MASS_KG - SPRUNG_CARRIAGE_MASS_KG - SPRUNG_CUP_MASS_KG
    return (
        _SDF_HEAD + '  <model name="basket">\n'
        "    <!-- The bracket's link frame is the flange's (panda_link8). -->\n"
        '    <link name="basket">\n'
        + _small_inertial(bracket_mass, -0.015 - SPRUNG_STROKE_M, 0.06)
        + "".join(_bracket_shapes(SPRUNG_STROKE_M))
        + "    </link>\n"
        '    <link name="basket_carriage">\n'
        + _small_inertial(SPRUNG_CARRIAGE_MASS_KG, 0.0, BASKET_AXIS_OFFSET_M)
        + "    </link>\n"
        '    <link name="basket_cup">\n'
        + _cup_inertial(SPRUNG_CUP_MASS_KG, rim)
        + "".join(_cup_shapes(rim))
        + "    </link>\n"
        + (_pad_link("basket_cup", pad) if pad else "")
        + "    <!-- Positive: the carriage pushed into its rail, from the stop at 0. -->\n"
        '    <joint name="basket_mount" type="prismatic">\n'
        "      <parent>basket</parent><child>basket_carriage</child>\n"
        "      <axis><xyz>-1 0 0</xyz>"
        f"<limit><lower>0</lower><upper>{SPRUNG_STROKE_M}</upper><effort>0</effort></limit>"
        "</axis>\n"
        "    </joint>\n"
        + _basket_center_frame(rim)
        + "  </model>\n</sdf>\n"
    )


def main() -> None:
    """Writes every generated model file into the shipped models folder."""
    for name, text in (("panda_arm.urdf", make_urdf()), ("basket.sdf", make_basket_sdf()),
                       ("basket_sprung.sdf", make_sprung_basket_sdf()),
                       ("basket_padded.sdf", make_basket_sdf(PAD)),
                       ("basket_sprung_padded.sdf", make_sprung_basket_sdf(PAD))):
        shipped_file(name).write_text(text)
        print(f"wrote {shipped_file(name)}")


if __name__ == "__main__":
    main()
