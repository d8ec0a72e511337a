"""The kanayama baseline written again as a Python law, from the seam's inputs alone
(docs/laws.md). Run it against the built-in law:

    python3 examples/python_law/kanayama_law.py scenes/baseline_square.yaml

It gives the built-in ``kanayama`` law's trajectory within 1e-9 m (tests/python)."""
import sys

import numpy

import formation


class KanayamaLaw:
    """Kanayama et al. (1990) tracking of each robot's slot, in NumPy."""

    # Its own scene keys, as controller.<key> with default and bounds.
    keys = {"k_x": (2.0, 1e-12, 1e6), "k_y": (4.0, 1e-12, 1e6), "k_theta": (4.0, 1e-12, 1e6)}

    def reset(self, robots):
        # Memory: each robot's reference heading θ_r, first its start heading.
        self.theta_r = {robot["index"]: robot["start"][3] for robot in robots}

    def compute(self, t, level):
        p = level.params
        vx, vy, ax, ay = level.target_vx, level.target_vy, level.target_ax, level.target_ay
        v_r = numpy.hypot(vx, vy)
        kept = numpy.array([self.theta_r[i] for i in level.robots])
        moving = v_r >= level.v_min
        safe_v_r = numpy.where(moving, v_r, 1.0)
        theta_r = numpy.where(moving, numpy.arctan2(vy, vx), kept)
        omega_r = numpy.where(moving, (vx * ay - vy * ax) / (safe_v_r * safe_v_r), 0.0)
        for i, heading in zip(level.robots, theta_r):
            self.theta_r[i] = heading
        s, c = numpy.sin(level.theta), numpy.cos(level.theta)
        dx, dy = level.target_x - level.x, level.target_y - level.y
        e_x = c * dx + s * dy
        e_y = -s * dx + c * dy
        e_theta = numpy.arctan2(numpy.sin(theta_r - level.theta), numpy.cos(theta_r - level.theta))
        v = v_r * numpy.cos(e_theta) + p["k_x"] * e_x
        omega = omega_r + v_r * (p["k_y"] * e_y + p["k_theta"] * numpy.sin(e_theta))
        v = numpy.clip(v, -level.v_max, level.v_max)
        v = numpy.where(level.forward_only != 0, numpy.maximum(v, 0.0), v)
        increment = omega / level.lambda_theta
        limit = level.omega_max / level.lambda_theta
        increment = numpy.clip(increment, -limit, limit)
        return v, level.theta + increment


def main(scene_path):
    # The same scene twice: every robot on the built-in law, then on this one.
    scene = formation.load_scene(scene_path, {"controller.law": "kanayama"})
    law = KanayamaLaw()
    python_scene = formation.load_scene(scene_path, {"controller.law": "python_kanayama"},
                                        laws={"python_kanayama": law})
    built_in = formation.run(scene)
    mine = formation.run(python_scene, laws={"python_kanayama": law})
    gap = numpy.hypot(built_in.trajectory["x"] - mine.trajectory["x"],
                      built_in.trajectory["y"] - mine.trajectory["y"]).max()
    print(f"{scene.name}: built-in kanayama {built_in.status}, Python kanayama {mine.status}; "
          f"largest position difference {gap:.3g} m")
    return 0 if gap < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "scenes/baseline_square.yaml"))
