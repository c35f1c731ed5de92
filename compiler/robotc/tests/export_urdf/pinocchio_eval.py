"""Pinocchio's models of a URDF at one state, for the tests of `robotc export urdf`.

Reads a JSON request on standard input: {"urdf": PATH, "root": LINK, "gravity": [g in the root
link's frame], "q", "v", "a", "tau": {URDF joint name: value}, "links": [URDF link names]} and
writes {"rnea", "aba": {joint: value}, "crba": {joint: {joint: value}}, "poses": {link: 4x4
rows}, "damping", "friction": {joint: value}} (fixed base; a continuous joint's configuration
is (cos q, sin q)).
"""

import json
import sys

import numpy as np
import pinocchio as pin

request = json.load(sys.stdin)
model = pin.buildModelFromUrdf(request["urdf"])
data = model.createData()
moving = [(i, name) for i, name in enumerate(model.names) if i > 0]


def configuration(values):
    q = pin.neutral(model)
    for i, name in moving:
        joint = model.joints[i]
        if joint.nq == 2:
            q[joint.idx_q : joint.idx_q + 2] = [np.cos(values[name]), np.sin(values[name])]
        else:
            q[joint.idx_q] = values[name]
    return q


def tangent(values):
    x = np.zeros(model.nv)
    for i, name in moving:
        x[model.joints[i].idx_v] = values[name]
    return x


def finite(x):
    """JSON has no infinity: Pinocchio's "no limit" is null."""
    return x if np.isfinite(x) else None


q = configuration(request["q"])
v, a, tau = (tangent(request[k]) for k in ("v", "a", "tau"))
pin.framesForwardKinematics(model, data, q)
root = data.oMf[model.getFrameId(request["root"], pin.BODY)].rotation
model.gravity.linear = root @ np.array(request["gravity"])
rnea = pin.rnea(model, data, q, v, a)
crba = pin.crba(model, data, q)
crba = np.triu(crba) + np.triu(crba, 1).T
aba = pin.aba(model, data, q, v, tau)
pin.framesForwardKinematics(model, data, q)
idx = {name: model.joints[i].idx_v for i, name in moving}
json.dump(
    {
        "rnea": {n: rnea[k] for n, k in idx.items()},
        "aba": {n: aba[k] for n, k in idx.items()},
        "crba": {n: {m: crba[k, l] for m, l in idx.items()} for n, k in idx.items()},
        "poses": {
            name: data.oMf[model.getFrameId(name, pin.BODY)].homogeneous.tolist() for name in request["links"]
        },
        "damping": {n: model.damping[k] for n, k in idx.items()},
        "friction": {n: model.friction[k] for n, k in idx.items()},
        "limits": {
            name: [
                finite(model.lowerPositionLimit[model.joints[i].idx_q]),
                finite(model.upperPositionLimit[model.joints[i].idx_q]),
                finite(model.velocityLimit[model.joints[i].idx_v]),
                finite(model.effortLimit[model.joints[i].idx_v]),
            ]
            for i, name in moving
        },
    },
    sys.stdout,
)
