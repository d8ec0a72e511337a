#!/usr/bin/python3
"""An independent implementation of NOTES.md and the ideal backend's discrete scheme, in plain
Python with the standard library's math, used to cross-check the C++ testbed: the paper's law,
kanayama and lpsi (from their equations: formation/kanayama.h, issue 34's l-psi).

Usage: ideal_reference.py RUN_DIR [TOLERANCE_M]

Reads RUN_DIR/scene.yaml (the resolved scene the run wrote; only the subset of YAML that
file uses is parsed here) and RUN_DIR/trajectory.csv, simulates the same scene, and compares
positions at every logged sample. Exits non-zero when any robot is further than TOLERANCE_M
(default 1e-6 m) from the reference at any sample.
"""
import csv
import math
import re
import sys


def parse_resolved_scene(text):
    """The resolved scene is written by ResolvedSceneYaml in a fixed flow style."""
    def number(key, where):
        return float(re.search(r'\b' + key + r': ([^,}\s]+)', where).group(1))

    def text_value(key, where):
        return re.search(r'\b' + key + r': "((?:[^"\\]|\\.)*)"', where).group(1)

    def shape(key, where):
        """A follower's distance or angle: a number, or an expression in t (quoted)."""
        value = re.search(r'\b' + key + r': ("(?:[^"\\]|\\.)*"|[^,}\s]+)', where).group(1)
        return value[1:-1] if value.startswith('"') else float(value)

    time_line = re.search(r'^time: \{.*\}$', text, re.M).group(0)
    scene = {"duration": number("duration", time_line), "dt": number("dt", time_line),
             "log_every": number("log_every", time_line)}
    blocks = re.split(r'\n(?=leader:|  - name:)', text)
    robots = []
    for block in blocks[1:]:
        robot = {"name": text_value("name", block)}
        start = re.search(r'start: \{[^}]*\}', block).group(0)
        robot["start"] = [number(k, start) for k in ("x", "y", "v", "theta")]
        lag = re.search(r'robot: \{[^}]*\}', block).group(0)
        robot["lambda_v"], robot["lambda_theta"] = number("lambda_v", lag), number("lambda_theta", lag)
        ctrl = re.search(r'controller: \{[^}]*\}', block).group(0)
        robot["law"] = re.search(r'law: (\w+)', ctrl).group(1)
        own = {"sliding_mode": ("lambda", "k", "switch_slope"), "kanayama": ("k_x", "k_y", "k_theta"),
               "lpsi": ("k_l", "k_psi", "offset")}
        if robot["law"] not in own:
            sys.exit(f"the reference does not model law {robot['law']}")
        for key in own[robot["law"]] + ("v_min",):
            robot[key] = number(key, ctrl)
        robot["v_max"] = number("v_max", ctrl) if "v_max" in ctrl else math.inf
        robot["omega_max"] = number("omega_max", ctrl) if "omega_max" in ctrl else math.inf
        robot["sign"] = "switch: sign" in ctrl
        robot["hysteresis"] = "low_speed: hysteresis" in ctrl
        robot["forward"] = "direction: forward" in ctrl
        dist = re.search(r'disturbance: \{.*\}', block).group(0)
        robot["w_v"], robot["w_theta"] = text_value("v", dist), text_value("theta", dist)
        if block.startswith("leader:"):
            path = re.search(r'path: \{.*?\}', block).group(0)
            scene["path"] = (text_value("x", path), text_value("y", path))
            robot["follows"] = None
        else:
            robot["follows"] = text_value("follows", block)
            robot["d"], robot["phi"] = shape("distance", block), shape("angle", block)
            link = re.search(r'communication: \{[^}]*\}', block)
            robot["period"] = number("period", link.group(0)) if link and "period" in link.group(0) else 0.0
            robot["delay"] = number("delay", link.group(0)) if link else 0.0
            if link and number("loss", link.group(0)) > 0:
                sys.exit("the reference does not model lost messages (communication.loss > 0)")
        robots.append(robot)
    scene["robots"] = robots
    return scene


def expression(text):
    python = text.replace("^", "**")
    env = {name: getattr(math, name)
           for name in ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
                        "exp", "log", "log10", "log2", "sqrt")}
    env["ln"] = math.log
    env.update(pi=math.pi, e=math.e, abs=abs, min=min, max=max)
    code = compile(python, text, "eval")
    return lambda t: eval(code, env, {"t": t})


def sigma(s, robot):
    if robot["sign"]:
        return (s > 0) - (s < 0)
    return math.tanh(robot["switch_slope"] * s)


def command(state, target, robot, direction):
    """(Vc, θc, s): the law, and the robot's direction s for the next instant."""
    x, y, v, th = state
    px, py, vx, vy, ax, ay = target
    c, s = math.cos(th), math.sin(th)
    ex, ey = x - px, y - py
    exd, eyd = v * c - vx, v * s - vy
    sx, sy = exd + robot["lambda"] * ex, eyd + robot["lambda"] * ey
    axs = ax - robot["lambda"] * exd - robot["k"] * sigma(sx, robot)
    ays = ay - robot["lambda"] * eyd - robot["k"] * sigma(sy, robot)
    a_t, a_n = c * axs + s * ays, -s * axs + c * ays
    eps = robot["v_min"]
    if robot["forward"]:  # never reverse: V̄ = V when V ≥ ε, else ε
        vbar = v if v >= eps else eps
    elif robot["hysteresis"]:  # keep s while |V| < ε
        if v >= eps:
            direction = 1.0
        elif v <= -eps:
            direction = -1.0
        vbar = v if abs(v) >= eps else eps * direction
    else:  # Remark 1 as published, sgn(0) = +1
        vbar = v if abs(v) >= eps else (-eps if v < 0 else eps)
    vc = min(max(v + a_t / robot["lambda_v"], -robot["v_max"]), robot["v_max"])
    if robot["forward"]:
        vc = max(vc, 0.0)
    inc_max = robot["omega_max"] / robot["lambda_theta"]
    tc = th + min(max(a_n / (robot["lambda_theta"] * vbar), -inc_max), inc_max)
    return vc, tc, direction


def wrap(angle):
    """Into (-pi, pi]."""
    wrapped = math.remainder(angle, 2 * math.pi)
    return wrapped + 2 * math.pi if wrapped <= -math.pi else wrapped


def clamp_v(v, robot):
    v = min(max(v, -robot["v_max"]), robot["v_max"])
    return max(v, 0.0) if robot["forward"] else v


def kanayama(state, target, robot, theta_r):
    """(Vc, θc, θ_r): Kanayama et al. (1990) on the slot target (formation/kanayama.h)."""
    x, y, _, th = state
    px, py, vx, vy, ax, ay = target
    v_r = math.hypot(vx, vy)
    omega_r = 0.0
    if v_r >= robot["v_min"]:
        theta_r = math.atan2(vy, vx)
        omega_r = (vx * ay - vy * ax) / v_r ** 2
    c, s = math.cos(th), math.sin(th)
    e_x, e_y = c * (px - x) + s * (py - y), -s * (px - x) + c * (py - y)
    e_th = math.atan2(math.sin(theta_r - th), math.cos(theta_r - th))
    v = clamp_v(v_r * math.cos(e_th) + robot["k_x"] * e_x, robot)
    omega = omega_r + v_r * (robot["k_y"] * e_y + robot["k_theta"] * math.sin(e_th))
    omega = min(max(omega, -robot["omega_max"]), robot["omega_max"])
    return v, th + omega / robot["lambda_theta"], theta_r


def lpsi(state, received, slot, robot):
    """(Vc, θc): Desai, Ostrowski and Kumar's l-psi control, written from issue 34's equations:
    the control point c = p + δ e(θ) seen from the robot followed, r = R(θ_L)^T (c - p_L)."""
    x, y, _, th = state
    (lx, ly, lv, lth), w = received
    d, phi, d_rate, phi_rate = slot
    delta = robot["offset"]
    e = lambda a: (math.cos(a), math.sin(a))
    J = lambda v: (-v[1], v[0])
    dot = lambda a, b: a[0] * b[0] + a[1] * b[1]
    cross = lambda a, b: a[0] * b[1] - a[1] * b[0]
    c = (x + delta * math.cos(th) - lx, y + delta * math.sin(th) - ly)
    r = (dot(e(lth), c), dot(J(e(lth)), c))  # R(θ_L)^T c: its rows are e(θ_L) and J e(θ_L)
    l, psi = math.hypot(*r), math.atan2(-r[1], -r[0])
    q = (-d * math.cos(phi), -d * math.sin(phi))
    q_rate = (-d_rate * math.cos(phi) + d * phi_rate * math.sin(phi),
              -d_rate * math.sin(phi) - d * phi_rate * math.cos(phi))
    u = (q[0] + delta, q[1])
    l_star, psi_star = math.hypot(*u), math.atan2(-u[1], -u[0])
    l_star_rate, psi_star_rate = dot(u, q_rate) / l_star, cross(u, q_rate) / l_star ** 2
    l_rate = l_star_rate + robot["k_l"] * (l_star - l)
    psi_rate = psi_star_rate + robot["k_psi"] * wrap(psi_star - psi)
    alpha = lth + psi
    ea, Jea = e(alpha), J(e(alpha))
    c_rate = tuple(lv * e(lth)[n] - w * l * Jea[n] - l_rate * ea[n] - l * psi_rate * Jea[n]
                   for n in range(2))
    v = clamp_v(dot(e(th), c_rate), robot)
    omega = dot(J(e(th)), c_rate) / delta
    omega = min(max(omega, -robot["omega_max"]), robot["omega_max"])
    return v, th + omega / robot["lambda_theta"]


def simulate(scene):
    robots = scene["robots"]
    index = {r["name"]: i for i, r in enumerate(robots)}
    order = [0]
    while len(order) < len(robots):
        for i, r in enumerate(robots):
            if i not in order and r["follows"] is not None and index[r["follows"]] in order:
                order.append(i)
    px, py = (expression(e) for e in scene["path"])
    wv = [expression(r["w_v"]) for r in robots]
    wt = [expression(r["w_theta"]) for r in robots]
    def shape_of(value):
        if isinstance(value, str):
            return expression(value)
        return lambda t: value

    def slot_of(robot):
        d, phi = shape_of(robot["d"]), shape_of(robot["phi"])
        return lambda t: (-d(t) * math.cos(phi(t)), -d(t) * math.sin(phi(t)))
    slot = [slot_of(r) if r["follows"] is not None else None for r in robots]
    states = [list(r["start"]) for r in robots]
    directions = [1.0 if r["start"][2] >= 0 else -1.0 for r in robots]
    # kanayama's kept reference heading, from the start heading.
    theta_refs = [r["start"][3] for r in robots]
    dt, steps = scene["dt"], round(scene["duration"] / scene["dt"])
    stride = round(scene["log_every"] / dt)
    h = 5e-4
    log = {}
    # What each robot broadcast at each step: its state, command and heading rate.
    sent = [[] for _ in robots]
    for k in range(steps + 1):
        t = k * dt
        cmds, rates = [None] * len(robots), [0.0] * len(robots)
        for i in order:
            r = robots[i]
            if r["follows"] is None:
                x0, xm, xp = px(t), px(t - h), px(t + h)
                y0, ym, yp = py(t), py(t - h), py(t + h)
                target = (x0, y0, (xp - xm) / (2 * h), (yp - ym) / (2 * h),
                          (xp - 2 * x0 + xm) / h ** 2, (yp - 2 * y0 + ym) / h ** 2)
            else:
                l = index[r["follows"]]
                # The newest message usable at k: sent at a multiple j of the period with
                # j + delay <= t_k; before any, the one sent at t = 0.
                period = round(r["period"] / dt) if r["period"] > 0 else 1
                delay = math.ceil(r["delay"] / dt - 1e-9)
                j = period * ((k - delay) // period) if k >= delay else 0
                (lx, ly, lv, lth), (lvc, _), w = sent[l][j]
                c, s = math.cos(lth), math.sin(lth)
                # q(t) = -d(t) (cos phi(t), sin phi(t)), its derivatives by central differences.
                (qx, qy), (qxm, qym), (qxp, qyp) = (slot[i](t), slot[i](t - h), slot[i](t + h))
                qdx, qdy = (qxp - qxm) / (2 * h), (qyp - qym) / (2 * h)
                qddx, qddy = (qxp - 2 * qx + qxm) / h ** 2, (qyp - 2 * qy + qym) / h ** 2
                rqx, rqy = c * qx - s * qy, s * qx + c * qy
                rqdx, rqdy = c * qdx - s * qdy, s * qdx + c * qdy
                rqddx, rqddy = c * qddx - s * qddy, s * qddx + c * qddy
                vdot = robots[l]["lambda_v"] * (lvc - lv)
                # p_d = p + R q; its velocity and acceleration with the leader's heading rate w
                # (J = rotation by +90 degrees):
                #   V (c, s) + w R J q + R q'
                #   R (V', V w) - w^2 R q + 2 w R J q' + R q''
                target = (lx + rqx, ly + rqy,
                          lv * c - w * rqy + rqdx, lv * s + w * rqx + rqdy,
                          c * vdot - s * lv * w - w * w * rqx - 2 * w * rqdy + rqddx,
                          s * vdot + c * lv * w - w * w * rqy + 2 * w * rqdx + rqddy)
            if r["law"] == "sliding_mode":
                vc, tc, directions[i] = command(states[i], target, r, directions[i])
            elif r["law"] == "kanayama":
                vc, tc, theta_refs[i] = kanayama(states[i], target, r, theta_refs[i])
            else:
                d_of, phi_of = shape_of(r["d"]), shape_of(r["phi"])
                slot_now = (d_of(t), phi_of(t), (d_of(t + h) - d_of(t - h)) / (2 * h),
                            (phi_of(t + h) - phi_of(t - h)) / (2 * h))
                vc, tc = lpsi(states[i], ((lx, ly, lv, lth), w), slot_now, r)
            cmds[i] = (vc, tc)
            rates[i] = r["lambda_theta"] * (cmds[i][1] - states[i][3]) + wt[i](t)
            sent[i].append((tuple(states[i]), cmds[i], rates[i]))
        if k % stride == 0:
            log[k] = [(s[0], s[1]) for s in states]
        if k == steps:
            break
        for i, r in enumerate(robots):
            x, y, v, th = states[i]
            vc, tc = cmds[i]

            def f(vv, tt, time):
                return (vv * math.cos(tt), vv * math.sin(tt),
                        r["lambda_v"] * (vc - vv) + wv[i](time),
                        r["lambda_theta"] * (tc - tt) + wt[i](time))
            k1 = f(v, th, t)
            k2 = f(v + dt / 2 * k1[2], th + dt / 2 * k1[3], t + dt / 2)
            k3 = f(v + dt / 2 * k2[2], th + dt / 2 * k2[3], t + dt / 2)
            k4 = f(v + dt * k3[2], th + dt * k3[3], t + dt)
            states[i] = [a + dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
                         for a, b1, b2, b3, b4 in zip((x, y, v, th), k1, k2, k3, k4)]
    return log, stride


def main():
    run_dir = sys.argv[1]
    tolerance = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-6
    scene = parse_resolved_scene(open(run_dir + "/scene.yaml").read())
    log, stride = simulate(scene)
    names = [r["name"] for r in scene["robots"]]
    worst = {name: 0.0 for name in names}
    rows = 0
    with open(run_dir + "/trajectory.csv", newline="") as handle:
        for row in csv.DictReader(handle):
            k = round(float(row["t"]) / scene["dt"])
            i = names.index(row["robot"])
            rx, ry = log[k][i]
            deviation = math.hypot(float(row["x"]) - rx, float(row["y"]) - ry)
            # max() keeps its first argument when the second is NaN: a NaN must fail.
            if not math.isfinite(deviation):
                sys.exit(f"t = {row['t']}, {row['robot']}: non-finite position or deviation")
            worst[row["robot"]] = max(worst[row["robot"]], deviation)
            rows += 1
    print(f"{rows} rows compared; max position deviation per robot [m]:")
    for name in names:
        print(f"  {name}: {worst[name]:.3e}")
    if rows != len(names) * len(log):
        sys.exit(f"expected {len(names) * len(log)} rows, found {rows}")
    if max(worst.values()) > tolerance:
        sys.exit(f"deviation above {tolerance} m")


if __name__ == "__main__":
    main()
