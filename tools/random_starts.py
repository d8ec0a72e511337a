#!/usr/bin/env python3
"""Monte Carlo of random starts, ideal model against physics (issue 9's check).

Draws N random starts of a scene (every robot's heading uniform in ±π, half of the draws with
every robot at rest, the other half keeping the scene's start speeds), runs `formation compare
--backends` on each and prints, per backend after the first (the reference, the ideal model by
default), how many converge, how many end unstable, and how many end in the reference run's
formation (every final position within 0.1 m of the reference run's), one column per backend.

  tools/random_starts.py [--scene FILE] [--runs 30] [--duration 30] [--seed 1]
                         [--set controller.KEY=VALUE ...] [--model FILE] [--jobs 2] [--keep DIR]
                         [--backends ideal,bullet,ode]

A run converges when its status is ok and every robot ends within 5 cm of its slot.
"""
import argparse, concurrent.futures, json, math, os, random, re, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONVERGED = 0.05   # m, every robot's final |e|
SAME_FORMATION = 0.1  # m, every robot's final position against the ideal run's


def variant(text, rng, at_rest, settings, model, duration):
    """The scene text with random headings, optionally at rest, and the overrides applied."""
    def start(match):
        fields = dict(re.findall(r"(\w+):\s*([-\d.e]+)", match.group(1)))
        fields["theta"] = repr(rng.uniform(-math.pi, math.pi))
        if at_rest:
            fields["v"] = "0.0"
        return "start: {" + ", ".join(f"{k}: {v}" for k, v in fields.items()) + "}"
    text = re.sub(r"start:\s*\{([^}]*)\}", start, text)
    text = re.sub(r"time:\s*\{[^}]*\}", f"time: {{duration: {duration}, dt: 0.001, log_every: 0.01}}", text)
    for key in settings:  # the scene's own value of an overridden key goes
        text = re.sub(rf"^  {key}:.*\n", "", text, flags=re.M)
    extra = "".join(f"  {k}: {v}\n" for k, v in settings.items())
    if extra:
        text = re.sub(r"^controller:\s*\n", "controller:\n" + extra, text, count=1, flags=re.M)
    if model:
        text = f"model: {model}\n" + text
    return text


def run_one(index, text, keep, backends):
    directory = os.path.join(keep, f"run_{index:03d}")
    os.makedirs(directory, exist_ok=True)
    scene = os.path.join(directory, "scene_in.yaml")
    open(scene, "w").write(text)
    out = os.path.join(directory, "compare")
    proc = subprocess.run([os.path.join(ROOT, "build", "formation"), "compare", scene, "--out", out,
                           "--backends", ",".join(backends), "--force", "-q"],
                          capture_output=True, text=True)
    if proc.returncode not in (0, 3):
        raise SystemExit(f"run {index}: formation compare exited {proc.returncode}: {proc.stderr}")
    result = {}
    for backend in backends:
        summary = json.load(open(os.path.join(out, backend, "summary.json")))
        errors = [r["final_error"] for r in summary["robots"]]
        result[backend] = {
            "status": summary["status"],
            "converged": summary["status"] == "ok" and all(e is not None and e < CONVERGED for e in errors),
            "message": summary["message"],
        }
    for k, backend in enumerate(backends[1:]):
        name = "comparison.json" if k == 0 else f"comparison_{backend}.json"
        comparison = json.load(open(os.path.join(out, name)))
        deviations = [r["final_position_deviation"] for r in comparison["robots"]]
        result[backend]["same_formation"] = all(d is not None and d < SAME_FORMATION for d in deviations)
        result[backend]["differences"] = comparison.get("differences", [])
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", default=os.path.join(ROOT, "scenes", "paper_square_limited.yaml"))
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--duration", type=float, default=30.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--set", action="append", default=[], help="controller.KEY=VALUE")
    parser.add_argument("--model", default="")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--keep", default="")
    parser.add_argument("--backends", default="ideal,bullet",
                        help="comma-separated, the first the reference (default ideal,bullet)")
    args = parser.parse_args()
    backends = [b for b in args.backends.split(",") if b]
    if len(backends) < 2 or len(set(backends)) != len(backends):
        parser.error(f"--backends {args.backends}: two or more different backends, the first the reference")
    if not os.access(os.path.join(ROOT, "build", "formation"), os.X_OK):
        parser.error("build/formation is missing: run tools/setup.sh first")
    settings = {}
    for item in args.set:
        key, _, value = item.partition("=")
        if not key.startswith("controller.") or not value:
            parser.error(f"--set {item}: expected controller.KEY=VALUE")
        settings[key[len("controller."):]] = value
    rng = random.Random(args.seed)
    text = open(args.scene).read()
    texts = [variant(text, rng, i % 2 == 0, settings, args.model, args.duration) for i in range(args.runs)]
    keep = args.keep or tempfile.mkdtemp(prefix="random_starts_")
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda item: run_one(item[0], item[1], keep, backends), enumerate(texts)))
    n = len(results)
    count = lambda f: sum(1 for r in results if f(r))
    reference = backends[0]
    settings_text = ", ".join(f"{k}: {v}" for k, v in settings.items()) or "as in the scene"
    print(f"{os.path.basename(args.scene)}, {n} random starts ({args.duration:g} s, seed {args.seed}), controller {settings_text}"
          + (f", model {args.model}" if args.model else ""))
    print(f"  {reference} converged {count(lambda r: r[reference]['converged'])}/{n}")
    print(f"  | {'backend':8} | converged | unstable (chassis flipped) | in the {reference} run's formation | converged there |")
    for backend in backends[1:]:
        converged = count(lambda r: r[backend]["converged"])
        unstable = count(lambda r: r[backend]["status"] == "unstable")
        flipped = count(lambda r: "flipped" in r[backend]["message"])
        same = count(lambda r: r[backend]["same_formation"])
        both = count(lambda r: r[backend]["same_formation"] and r[backend]["converged"])
        print(f"  | {backend:8} | {converged}/{n} | {unstable}/{n} ({flipped}) | {same}/{n} | {both}/{n} |")
    print(f"  runs kept in {keep}")


if __name__ == "__main__":
    main()
