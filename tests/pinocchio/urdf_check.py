#!/usr/bin/env python3
"""Checks a `.symo` written by `robotc import urdf` against Pinocchio's own model of the URDF.

    urdf_check.py URDF SYMO --robotc BIN [--seed S] [--states N] [--tip LINK]... [--merge-fixed] [--tol 1e-9]

Pinocchio builds the fixed-base model of the URDF (`pinocchio.buildModelFromUrdf`; with `--tip`, of the URDF
pruned to the links on the paths from the root to those links, as the import's `--tip` does; `--merge-fixed`
changes nothing here, since the merged links are still frames of the `.symo`). At N random
states (q, q̇, q̈, and τ for the direct dynamics), `robotc eval` evaluates the models of the `.symo`, without
friction and rotor inertia (Pinocchio's rnea has neither), and each is compared with Pinocchio:

    dyn  (GAMj)             with  pinocchio.rnea
    inm  (Aij, i >= j)      with  pinocchio.crba, symmetrised
    ddm  (QDPj)             with  pinocchio.aba
    fgm  (0Tk, every link)  with  pinocchio.framesForwardKinematics: data.oMf of the link's BODY frame

The `.symo` follows docs/urdf.md: every moving URDF joint is a joint of the same name, every URDF link a frame
(or joint) of its name, frame 0 is the root link; `robotc table --format json` maps names to frame numbers and
joint variables. The error of a model is the largest absolute difference divided by max(1, the largest
magnitude of Pinocchio's values of that model), i.e. absolute for values up to 1, relative above. Prints the
error of each model and exits 1 when one is above the tolerance, 2 when the check cannot run (a joint or link
missing from the `.symo`, a `robotc` failure).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pinocchio as pin

MODELS = ("dyn", "inm", "ddm", "fgm")


class Unusable(Exception):
    """The check cannot run: exit 2 with the message."""


def pruned_urdf(path, tips):
    """The URDF text keeping only the links on the paths from the root to `tips` (and the joints between
    them), or None without tips."""
    if not tips:
        return None
    tree = ET.parse(path)
    robot = tree.getroot()
    parent_of = {j.find("child").get("link"): j.find("parent").get("link") for j in robot.findall("joint")}
    keep = set()
    for tip in tips:
        if tip not in {link.get("name") for link in robot.findall("link")}:
            raise Unusable(f"--tip {tip}: no link of that name in {path}")
        link = tip
        while link is not None and link not in keep:
            keep.add(link)
            link = parent_of.get(link)
    for element in list(robot):
        if element.tag == "link" and element.get("name") not in keep:
            robot.remove(element)
        elif element.tag == "joint" and element.find("child").get("link") not in keep:
            robot.remove(element)
        elif element.tag == "transmission":  # it names joints that may be gone
            robot.remove(element)
    return ET.tostring(robot, encoding="unicode")


def pinocchio_model(path, tips):
    text = pruned_urdf(path, tips)
    return pin.buildModelFromUrdf(path) if text is None else pin.buildModelFromXML(text)


class Robotc:
    """`robotc` on one `.symo`: the table, and `eval` of a model at given values."""

    def __init__(self, binary, symo, workdir):
        self.binary, self.symo, self.workdir = binary, symo, workdir

    def run(self, args):
        out = subprocess.run([self.binary, "--color", "never", *args, self.symo], capture_output=True, text=True)
        if out.returncode != 0:
            raise Unusable(f"robotc {' '.join(args)} {self.symo} failed ({out.returncode}):\n{out.stderr[:2000]}")
        return json.loads(out.stdout)

    def table(self):
        return self.run(["table", "--format", "json"])

    def eval(self, model, values, tag, extra=()):
        path = os.path.join(self.workdir, f"{tag}.json")
        with open(path, "w") as f:
            json.dump(values, f)
        return self.run(["eval", "--model", model, "--values", path, "--without", "friction,rotor-inertia", *extra])


class Joint:
    """A moving joint: Pinocchio's indices and the `.symo` frame that carries it."""

    def __init__(self, model, index, frame):
        jmodel = model.joints[index]
        self.name = model.names[index]
        self.idx_q, self.idx_v = jmodel.idx_q, jmodel.idx_v
        self.j = frame["j"]
        self.var, self.qp, self.qdp = frame["q"], frame["qp"], frame["qdp"]
        kind = jmodel.shortname()
        # Pinocchio's continuous joints (RUB…) store q as (cos q, sin q); the others as q
        self.unbounded = kind.startswith("JointModelRUB")
        self.prismatic = kind.startswith("JointModelP")
        if (jmodel.nq, jmodel.nv) != ((2, 1) if self.unbounded else (1, 1)):
            raise Unusable(f"joint {self.name}: Pinocchio's {kind} is not a one-degree-of-freedom joint")
        if frame["sigma"] != (1 if self.prismatic else 0):
            raise Unusable(f"joint {self.name}: Pinocchio's {kind}, but sigma = {frame['sigma']} in the .symo")


def candidates(name):
    """The `.symo` names the import may have written for a URDF name, in its order of preference: the name
    itself when it is valid and free, else with `_` for the characters a name cannot hold, `_` before a
    leading digit, a `_link_`/`_joint_` suffix on a keyword, and `_2`, `_3`… on a name already taken
    (docs/urdf.md)."""
    base = re.sub(r"[^0-9A-Za-z_]", "_", name)
    base = base if re.match(r"[A-Za-z_]", base) else "_" + base
    stems = [base, base + "_link_", base + "_joint_"]
    return [name] + stems + [f"{stem}_{k}" for k in range(2, 10) for stem in stems]


def symo_names(urdf_names, pools):
    """URDF name → `.symo` name, each taken from the first pool (a set of frame names) that has one of its
    candidates unclaimed; exact names are claimed first. A wrong match makes the check fail (it compares
    another joint's torques, another frame's pose) unless the two frames have the same pose."""
    found = {}
    for pool in pools:
        for name in urdf_names:
            if name not in found and name in pool:
                found[name] = name
    claimed = set(found.values())
    for pool in pools:
        for name in urdf_names:
            if name in found:
                continue
            for candidate in candidates(name):
                if candidate in pool and candidate not in claimed:
                    found[name] = candidate
                    claimed.add(candidate)
                    break
    return found


def joints_of(model, table):
    """The moving joints, in Pinocchio's order, each matched by name with a moving frame of the table."""
    frames = {f["name"]: f for f in table["frames"]}
    names = symo_names(list(model.names[1:]), [{f["name"] for f in table["frames"] if f["q"] is not None}])
    joints = []
    for index in range(1, model.njoints):
        name = model.names[index]
        frame = frames.get(names.get(name))
        if frame is None or frame["q"] is None:
            raise Unusable(f"URDF joint {name}: no moving joint of that name in the .symo")
        joints.append(Joint(model, index, frame))
    moving = {f["name"] for f in table["frames"] if f["q"] is not None}
    extra = moving - {names[j.name] for j in joints}
    if extra:
        raise Unusable(f"the .symo has moving joints that Pinocchio's model has not: {sorted(extra)}")
    return joints


def body_frames(model, table):
    """(`.symo` name, Pinocchio frame id, `.symo` frame number) for every URDF link of the model: the links
    are fixed frames of the `.symo`, `frame` statements (massless) preferred to fixed joints."""
    frames = {f["name"]: f["j"] for f in table["frames"]}
    massless = {link["j"]: link["massless"] for link in table["links"]}
    fixed = [f for f in table["frames"] if f["sigma"] == 2]
    pools = [{f["name"] for f in fixed if massless.get(f["j"])}, {f["name"] for f in fixed}]
    bodies = [(fid, frame.name) for fid, frame in enumerate(model.frames) if frame.type == pin.FrameType.BODY]
    names = symo_names([name for _, name in bodies], pools)
    links = []
    for fid, name in bodies:
        if name not in names:
            raise Unusable(f"URDF link {name}: no frame of that name in the .symo")
        links.append((names[name], fid, frames[names[name]]))
    return links


def compare(items):
    """(error, label of the worst item) of [(label, robotc values, Pinocchio values)]: the largest absolute
    difference over max(1, the largest magnitude of Pinocchio's values)."""
    scale = max([1.0] + [float(np.max(np.abs(np.asarray(p, float)))) for _, _, p in items])
    diffs = [(float(np.max(np.abs(np.asarray(r, float) - np.asarray(p, float)))), label) for label, r, p in items]
    diff, label = max(diffs)
    return diff / scale, label


def inertia_name(i, j):
    return f"A{i}{j}" if i < 10 and j < 10 else f"A{i}_{j}"


def check_state(model, joints, links, robotc, rng, k):
    """{model: (error, worst item)} at one random state."""
    data = model.createData()
    n = model.nv
    qs = np.array([rng.uniform(-0.5, 0.5) if j.prismatic else rng.uniform(-np.pi, np.pi) for j in joints])
    v, a, a_aba = rng.uniform(-2, 2, n), rng.uniform(-3, 3, n), rng.uniform(-3, 3, n)
    q = np.zeros(model.nq)
    for j, x in zip(joints, qs):
        if j.unbounded:
            q[j.idx_q : j.idx_q + 2] = (np.cos(x), np.sin(x))
        else:
            q[j.idx_q] = x
    values = {}
    for j, x in zip(joints, qs):
        values[j.var], values[j.qp], values[j.qdp] = float(x), float(v[j.idx_v]), float(a[j.idx_v])
    # τ for the direct dynamics: Pinocchio's torques of another random acceleration, so its scale is the robot's
    tau = pin.rnea(model, data, q, v, a_aba).copy()
    ddm_values = {key: val for key, val in values.items() if not any(key == j.qdp for j in joints)}
    ddm_values.update({f"GAM{j.j}": float(tau[j.idx_v]) for j in joints})
    pairs = ",".join(f"0:{name}" for name, _, _ in links)
    positions = {j.var: values[j.var] for j in joints}
    calls = {"fgm": (positions, ("--frames", pairs))}
    if joints:  # a robot without moving joints has no dynamic model
        calls.update(dyn=(values, ()), inm=(positions, ()), ddm=(ddm_values, ("--outputs", "QDP*")))
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {m: pool.submit(robotc.eval, m, vals, f"{m}{k}", extra) for m, (vals, extra) in calls.items()}
        out = {m: f.result() for m, f in futures.items()}

    errors = {}
    if joints:
        tau_p = pin.rnea(model, data, q, v, a)
        errors["dyn"] = compare([(j.name, out["dyn"][f"GAM{j.j}"], tau_p[j.idx_v]) for j in joints])

        pin.crba(model, data, q)
        m_p = np.triu(data.M) + np.triu(data.M, 1).T
        errors["inm"] = compare([
            (f"{ji.name}, {jj.name}", out["inm"][inertia_name(max(ji.j, jj.j), min(ji.j, jj.j))], m_p[ji.idx_v, jj.idx_v])
            for ji in joints for jj in joints
        ])

        qdd_p = pin.aba(model, data, q, v, tau)
        errors["ddm"] = compare([(j.name, out["ddm"][f"QDP{j.j}"], qdd_p[j.idx_v]) for j in joints])

    pin.framesForwardKinematics(model, data, q)
    poses = []
    for name, fid, number in links:
        t_r = [[out["fgm"][f"T0T{number}{r}{s}"] for s in range(1, 5)] for r in range(1, 4)]
        poses.append(compare([(name, t_r, data.oMf[fid].homogeneous[:3, :])]))
    errors["fgm"] = max(poses)
    return errors


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("urdf")
    parser.add_argument("symo")
    parser.add_argument("--robotc", required=True, help="the robotc binary")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--states", type=int, default=5)
    parser.add_argument("--tip", action="append", default=[], help="a link the import kept the path to (repeatable)")
    parser.add_argument("--merge-fixed", action="store_true", help="the import merged fixed joints (no change here)")
    parser.add_argument("--exact", action="store_true", help="the import did not snap angles (no change here)")
    parser.add_argument("--tol", type=float, default=1e-9)
    args = parser.parse_args(argv)
    try:
        model = pinocchio_model(args.urdf, args.tip)
        with tempfile.TemporaryDirectory() as workdir:
            robotc = Robotc(args.robotc, args.symo, workdir)
            table = robotc.table()
            joints = joints_of(model, table)
            links = body_frames(model, table)
            rng = np.random.default_rng(args.seed)
            worst = {}
            for k in range(args.states):
                for m, e in check_state(model, joints, links, robotc, rng, k).items():
                    worst[m] = max(worst.get(m, e), e)
    except Unusable as e:
        print(f"{args.urdf}: cannot check: {e}", file=sys.stderr)
        return 2
    print(f"{args.urdf}: {len(joints)} joints, {len(links)} links, {args.states} states (seed {args.seed}); "
          f"error = max |robotc - pinocchio| / max(1, max |pinocchio|), tolerance {args.tol:g}")
    failed = [m for m in worst if not worst[m][0] <= args.tol]
    for m in MODELS:
        if m not in worst:
            print(f"  {m}: no moving joint")
            continue
        e, where = worst[m]
        print(f"  {m}: {e:.3e} (worst: {'link' if m == 'fgm' else 'joint'} {where}){'  FAILED' if m in failed else ''}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
