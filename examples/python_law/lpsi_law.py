"""Desai, Ostrowski and Kumar's l-psi control written as a Python law from its equations
(docs/laws.md, "lpsi") and the seam's formation inputs: what each follower received of the
robot it follows, and its slot d, phi with their rates. It commands a turn rate
(``output = "turn_rate"``). Run it against the built-in law:

    python3 examples/python_law/lpsi_law.py scenes/chain.yaml

It gives the built-in ``lpsi`` law's trajectory within 1e-9 m (tests/python)."""
import sys

import numpy

import formation


def wrap(angle):
    """Into (-pi, pi]."""
    wrapped = numpy.remainder(angle + numpy.pi, 2 * numpy.pi) - numpy.pi
    return numpy.where(wrapped <= -numpy.pi, wrapped + 2 * numpy.pi, wrapped)


class LpsiLaw:
    """l-psi control of each follower's distance and bearing to the robot it follows."""

    keys = {"k_l": (1.0, 1e-12, 1e6), "k_psi": (1.0, 1e-12, 1e6), "offset": (0.1, 1e-12, 10.0)}
    output = "turn_rate"  # compute returns (v_cmd, omega_cmd)

    def compute(self, t, level):
        p = level.params
        delta = p["offset"]
        if (level.follows < 0).any():
            raise ValueError("l-psi is a follower law; the leader has no robot to follow")
        # The control point c = p + delta e(theta), seen from the robot followed.
        c_l, s_l = numpy.cos(level.received_theta), numpy.sin(level.received_theta)
        cx = level.x + delta * numpy.cos(level.theta) - level.received_x
        cy = level.y + delta * numpy.sin(level.theta) - level.received_y
        rx, ry = c_l * cx + s_l * cy, -s_l * cx + c_l * cy
        l, psi = numpy.hypot(rx, ry), numpy.arctan2(-ry, -rx)
        # The slot q = -d e(phi), its rate, and the target u = q + (delta, 0).
        d, phi = level.slot_distance, level.slot_angle
        d_rate, phi_rate = level.slot_distance_rate, level.slot_angle_rate
        qx, qy = -d * numpy.cos(phi), -d * numpy.sin(phi)
        qdx = -d_rate * numpy.cos(phi) + d * phi_rate * numpy.sin(phi)
        qdy = -d_rate * numpy.sin(phi) - d * phi_rate * numpy.cos(phi)
        ux, uy = qx + delta, qy
        l_star, psi_star = numpy.hypot(ux, uy), numpy.arctan2(-uy, -ux)
        l_rate = (ux * qdx + uy * qdy) / l_star + p["k_l"] * (l_star - l)
        psi_rate = (ux * qdy - uy * qdx) / l_star ** 2 + p["k_psi"] * wrap(psi_star - psi)
        alpha = level.received_theta + psi
        turn = level.received_heading_rate * l + l * psi_rate
        cdx = level.received_v * c_l + turn * numpy.sin(alpha) - l_rate * numpy.cos(alpha)
        cdy = level.received_v * s_l - turn * numpy.cos(alpha) - l_rate * numpy.sin(alpha)
        v = numpy.cos(level.theta) * cdx + numpy.sin(level.theta) * cdy
        omega = (-numpy.sin(level.theta) * cdx + numpy.cos(level.theta) * cdy) / delta
        v = numpy.clip(v, -level.v_max, level.v_max)
        v = numpy.where(level.forward_only != 0, numpy.maximum(v, 0.0), v)
        return v, numpy.clip(omega, -level.omega_max, level.omega_max)


def main(scene_path):
    # The same scene twice: the followers on the built-in law, then on this one.
    scene = formation.load_scene(scene_path, {"followers[*].controller.law": "lpsi"})
    law = LpsiLaw()
    python_scene = formation.load_scene(scene_path, {"followers[*].controller.law": "python_lpsi"},
                                        laws={"python_lpsi": law})
    built_in = formation.run(scene)
    mine = formation.run(python_scene, laws={"python_lpsi": law})
    gap = numpy.hypot(built_in.trajectory["x"] - mine.trajectory["x"],
                      built_in.trajectory["y"] - mine.trajectory["y"]).max()
    print(f"{scene.name}: built-in lpsi {built_in.status}, Python lpsi {mine.status}; "
          f"largest position difference {gap:.3g} m")
    return 0 if gap < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "scenes/chain.yaml"))
