#!/usr/bin/env python3
"""Writes models/go2/go2.urdf from Unitree's go2_description.urdf.

    python3 models/go2/make_go2_urdf.py ../shared/models/unitree_go2/go2_description.urdf > models/go2/go2.urdf

Merges every fixed link that carries mass into the moving body it is bolted
to (mass, centre of mass, inertia about the merged centre of mass by the
parallel-axis theorem; all those fixed joints are pure translations in
Unitree's file, checked below), keeps the foot links (the loader's contact
points) and drops meshes, materials and massless sensor links. Numbers are
written with 12 significant digits so the two files give the same dynamics
to ~1e-12 (tests/io/test_go2.cpp checks 1e-9). Plain Python, no numpy.
"""
import sys
import xml.etree.ElementTree as ET

LEGS = ["FL", "FR", "RL", "RR"]


def vec(s):
    return [float(x) for x in s.split()]


def g(x):
    return "0" if x == 0 else "%.12g" % x


def parse(path):
    root = ET.parse(path).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    joints = {j.get("name"): j for j in root.findall("joint")}
    return root, links, joints


def inertial(link):
    """(mass, com, I about com) in the link frame; None if massless."""
    i = link.find("inertial")
    if i is None:
        return None
    m = float(i.find("mass").get("value"))
    if m == 0.0:
        return None
    o = i.find("origin")
    if o is not None and any(v != 0.0 for v in vec(o.get("rpy", "0 0 0"))):
        sys.exit("inertial rpy not supported: " + link.get("name"))
    c = vec(o.get("xyz")) if o is not None else [0.0, 0.0, 0.0]
    t = i.find("inertia")
    a = {k: float(t.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    I = [[a["ixx"], a["ixy"], a["ixz"]], [a["ixy"], a["iyy"], a["iyz"]], [a["ixz"], a["iyz"], a["izz"]]]
    return m, c, I


def merge(parts):
    """parts: list of (m, com, I) in one frame -> merged (m, com, I about com)."""
    m = sum(p[0] for p in parts)
    c = [sum(p[0] * p[1][k] for p in parts) / m for k in range(3)]
    I = [[0.0] * 3 for _ in range(3)]
    for pm, pc, pI in parts:
        d = [pc[k] - c[k] for k in range(3)]
        dd = sum(x * x for x in d)
        for r in range(3):
            for s in range(3):
                I[r][s] += pI[r][s] + pm * ((dd if r == s else 0.0) - d[r] * d[s])
    return m, c, I


def fixed_child(joints, parent, child):
    """Translation of a fixed joint parent -> child (rpy must be zero)."""
    for j in joints.values():
        if j.get("type") == "fixed" and j.find("parent").get("link") == parent and j.find("child").get("link") == child:
            o = j.find("origin")
            if any(v != 0.0 for v in vec(o.get("rpy", "0 0 0"))):
                sys.exit("rotated fixed joint with mass: " + j.get("name"))
            return vec(o.get("xyz"))
    sys.exit("no fixed joint %s -> %s" % (parent, child))


def body(links, joints, name, extra):
    """Link `name` merged with its fixed children `extra` (names)."""
    parts = [inertial(links[name])]
    for e in extra:
        m, c, I = inertial(links[e])
        t = fixed_child(joints, name, e)
        parts.append((m, [c[k] + t[k] for k in range(3)], I))
    return merge([p for p in parts if p is not None])


def inertial_xml(ind, m, c, I):
    return (
        f'{ind}<inertial>\n'
        f'{ind}  <origin rpy="0 0 0" xyz="{g(c[0])} {g(c[1])} {g(c[2])}"/>\n'
        f'{ind}  <mass value="{g(m)}"/>\n'
        f'{ind}  <inertia ixx="{g(I[0][0])}" ixy="{g(I[0][1])}" ixz="{g(I[0][2])}" '
        f'iyy="{g(I[1][1])}" iyz="{g(I[1][2])}" izz="{g(I[2][2])}"/>\n'
        f'{ind}</inertial>\n'
    )


def joint_xml(j, parent):
    o = j.find("origin")
    a = j.find("axis")
    lim = j.find("limit")
    return (
        f'  <joint name="{j.get("name")}" type="revolute">\n'
        f'    <origin rpy="{o.get("rpy")}" xyz="{o.get("xyz")}"/>\n'
        f'    <parent link="{parent}"/>\n'
        f'    <child link="{j.find("child").get("link")}"/>\n'
        f'    <axis xyz="{a.get("xyz")}"/>\n'
        f'    <limit effort="{lim.get("effort")}" lower="{lim.get("lower")}" upper="{lim.get("upper")}" '
        f'velocity="{lim.get("velocity")}"/>\n'
        f'  </joint>\n'
    )


def main():
    root, links, joints = parse(sys.argv[1])
    base_extra = ["Head_upper"] + [l + "_hip_rotor" for l in LEGS]
    # Head_lower hangs on Head_upper: express it in the base frame first.
    hu = fixed_child(joints, "base", "Head_upper")
    hl = fixed_child(joints, "Head_upper", "Head_lower")
    mh, ch, Ih = inertial(links["Head_lower"])
    base_parts = [inertial(links["base"])]
    for e in base_extra:
        m, c, I = inertial(links[e])
        t = fixed_child(joints, "base", e)
        base_parts.append((m, [c[k] + t[k] for k in range(3)], I))
    base_parts.append((mh, [ch[k] + hu[k] + hl[k] for k in range(3)], Ih))
    for s in ("imu", "radar", "front_camera"):  # massless sensors: nothing to merge
        if inertial(links[s]) is not None:
            sys.exit("sensor link has mass: " + s)
    bm, bc, bI = merge(base_parts)
    total = sum(float(m.get("value")) for m in root.iter("mass"))

    out = []
    out.append(HEADER.replace("@TOTAL@", "%.3f" % total))
    out.append('<robot name="go2">\n')
    out.append('  <link name="base">\n')
    out.append('    <collision>\n      <origin rpy="0 0 0" xyz="0 0 0"/>\n'
               '      <geometry>\n        <box size="0.3762 0.0935 0.114"/>\n      </geometry>\n    </collision>\n')
    out.append(inertial_xml("    ", bm, bc, bI))
    out.append('  </link>\n')
    for L in LEGS:
        hip, thigh, calf, foot = L + "_hip", L + "_thigh", L + "_calf", L + "_foot"
        out.append(f'  <!-- {L} leg -->\n')
        out.append(joint_xml(joints[hip + "_joint"], "base"))
        m, c, I = body(links, joints, hip, [thigh + "_rotor"])
        out.append(f'  <link name="{hip}">\n' + inertial_xml("    ", m, c, I) + '  </link>\n')
        out.append(joint_xml(joints[thigh + "_joint"], hip))
        m, c, I = body(links, joints, thigh, [calf + "_rotor"])
        out.append(f'  <link name="{thigh}">\n' + inertial_xml("    ", m, c, I) + '  </link>\n')
        out.append(joint_xml(joints[calf + "_joint"], thigh))
        m, c, I = body(links, joints, calf, [])
        out.append(f'  <link name="{calf}">\n' + inertial_xml("    ", m, c, I) + '  </link>\n')
        t = fixed_child(joints, calf, foot)
        out.append(f'  <joint name="{foot}_joint" type="fixed">\n'
                   f'    <origin rpy="0 0 0" xyz="{g(t[0])} {g(t[1])} {g(t[2])}"/>\n'
                   f'    <parent link="{calf}"/>\n    <child link="{foot}"/>\n  </joint>\n')
        col = links[foot].find("collision")
        co = col.find("origin")
        r = col.find("geometry").find("sphere").get("radius")
        m, c, I = inertial(links[foot])
        out.append(f'  <link name="{foot}">\n'
                   f'    <collision>\n      <origin rpy="0 0 0" xyz="{co.get("xyz")}"/>\n'
                   f'      <geometry>\n        <sphere radius="{r}"/>\n      </geometry>\n    </collision>\n'
                   + inertial_xml("    ", m, c, I) + '  </link>\n')
    out.append('</robot>\n')
    sys.stdout.write("".join(out))


HEADER = """<?xml version="1.0" encoding="utf-8"?>
<!--
  Unitree Go2 quadruped: the quadctl project's own description for dynamics,
  written by models/go2/make_go2_urdf.py (see there) from Unitree's
  go2_description, robots/go2_description/urdf/go2_description.urdf in
  https://github.com/unitreerobotics/unitree_ros (snapshot d6f13aad; the copy
  used is /work/shared/models/unitree_go2/go2_description.urdf, see SOURCE.txt
  there). Unitree's licence for those figures, reproduced as it requires:

    BSD 3-Clause License

    Copyright (c) 2016-2022 HangZhou YuShu TECHNOLOGY CO.,LTD. ("Unitree Robotics")
    All rights reserved.

    Redistribution and use in source and binary forms, with or without
    modification, are permitted provided that the following conditions are met:

    * Redistributions of source code must retain the above copyright notice, this
      list of conditions and the following disclaimer.

    * Redistributions in binary form must reproduce the above copyright notice,
      this list of conditions and the following disclaimer in the documentation
      and/or other materials provided with the distribution.

    * Neither the name of the copyright holder nor the names of its
      contributors may be used to endorse or promote products derived from
      this software without specific prior written permission.

    THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS"
    AND ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE
    IMPLIED WARRANTIES OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE
    DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDER OR CONTRIBUTORS BE LIABLE
    FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL
    DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR
    SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER
    CAUSED AND ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY,
    OR TORT (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE
    OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.

  Rewritten for quadctl: no meshes, materials or sensor links; bodies merged
  (fixed links with mass folded into the moving body they are bolted to, by
  the parallel-axis theorem): base = base 6.921 + Head_upper 0.001
  + Head_lower 0.001 + 4 hip rotors 0.089; hip = hip 0.678 + thigh rotor 0.089;
  thigh = thigh 1.152 + calf rotor 0.089; calf 0.154; foot 0.04 (kept as the
  contact link: sphere of radius 0.022, centre 2 mm behind the foot origin as
  in Unitree's file). Legs FL, FR, RL, RR; joint, foot and leg link names as
  in Unitree's file. Joint limits and efforts as there: hip and thigh 23.7 N m,
  calf 45.43 N m. Total mass @TOTAL@ kg.
-->
"""

if __name__ == "__main__":
    main()
