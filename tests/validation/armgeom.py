"""Independent re-implementation of the arm's joint-coordinate kinematics and of straight-line
muscle lengths (docs/model.md §4-5, docs/muscles.md §4), for checking `armsweep muscles`.

Anatomical angles in degrees, as on the `armsweep muscles` command line:
  sflex, sabd, srot   shoulder flexion, abduction, external rotation
                      (alpha1 = sflex, alpha3 = -sabd, alpha2 = -srot, alpha2 being internal
                      rotation; Q = Ry(-a1) Rx(a3) Rz(a2) = Ry(-sflex) Rx(-sabd) Rz(-srot))
  flex, pron          elbow flexion (alpha4 = -flex), pronation about A-C (psi = -pron)
  wflex, wdev         wrist flexion (alpha8 = -wflex), ulnar deviation (alpha9 = wdev)
"""
import math

import numpy as np
import yaml

R0 = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], float)
PROX = {"humerus": "O", "ulna": "B", "radius": "A", "hand": "D"}


def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    i, k = (axis + 1) % 3, (axis + 2) % 3
    r = np.eye(3)
    r[i, i], r[i, k], r[k, i], r[k, k] = c, -s, s, c
    return r


def axis_angle(u, a):
    u = np.asarray(u, float) / np.linalg.norm(u)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k


class Model:
    def __init__(self, path):
        m = yaml.safe_load(open(path))
        self.pts = {b: {k: np.array(v, float) for k, v in m["bodies"][b]["points_mm"].items()}
                    for b in PROX}
        prox = m.get("muscle_point_origin", "proximal_joint") == "proximal_joint"
        self.muscles = []
        for mu in m["muscles"]:
            ends = []
            for key in ("origin", "insertion"):
                body, p = mu[key]["body"], np.array(mu[key]["point_mm"], float)
                if body != "trunk" and prox:
                    p = p + self.pts[body][PROX[body]]
                ends.append((body, p))
            self.muscles.append((mu["name"], float(mu["l0_mm"]), ends))

    def bodies(self, sflex=0, sabd=0, srot=0, flex=90, pron=90, wflex=0, wdev=0):
        d = math.pi / 180
        P = self.pts
        rh_ = rot(1, -sflex * d) @ rot(0, -sabd * d) @ rot(2, -srot * d) @ R0
        rh = -rh_ @ P["humerus"]["O"]
        a = rh + rh_ @ P["humerus"]["A"]
        b = rh + rh_ @ P["humerus"]["B"]
        ru_ = rh_ @ rot(1, -flex * d)
        ru = b - ru_ @ P["ulna"]["B"]
        uac = ru_ @ (P["radius"]["C"] - P["radius"]["A"])
        rr_ = axis_angle(uac, -pron * d) @ ru_
        rr = a - rr_ @ P["radius"]["A"]
        dd = rr + rr_ @ P["radius"]["D"]
        rp_ = rr_ @ rot(1, -wflex * d) @ rot(2, wdev * d)
        rp = dd - rp_ @ P["hand"]["D"]
        return {"trunk": (np.zeros(3), np.eye(3)), "humerus": (rh, rh_), "ulna": (ru, ru_),
                "radius": (rr, rr_), "hand": (rp, rp_)}

    def lengths(self, **pose):
        bd = self.bodies(**pose)
        out = []
        for _, _, ends in self.muscles:
            q = [bd[b][0] + bd[b][1] @ p for b, p in ends]
            out.append(float(np.linalg.norm(q[1] - q[0])))
        return out
