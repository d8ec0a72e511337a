#!/usr/bin/python3
"""One self-contained HTML page for a run, a comparison or a sweep directory.

Usage: report.py DIR OUT [--strip STRIP_DIR] [--replay REPLAY_JSON]
                                     (normally through `formation report DIR`)
       report.py --check DIR         (are DIR's logs and summaries whole?)

The page embeds every image (data: URIs) and every script, and fetches nothing. At its top, an
interactive 3-D replay: three.js (Debian's libjs-three, r111) inlined with replay.js, which
draws REPLAY_JSON (render/replay_scene.h). A small script sorts tables and drives the frame
preview. `formation report` draws the figures (plot_run.py, plot_sweep.py), renders the strip
of frames and writes the replay's JSON before calling this script; this script only reads what
is in DIR and lays it out.
"""
import base64
import html
import io
import json
import math
import os
import sys

from run_files import (TIME_AXIS_KEY, check_log_end, further_backends, guarded, read_csv,
                       read_json)

STRIP_WIDTH = 480     # [px] frames of the strip and the preview, downscaled when larger
PREVIEW_FRAMES = 90   # at most this many frames in the scrubbable preview
MAX_VIDEO_BYTES = 25e6
# three.js and its orbit controls, as Debian's libjs-three installs them (r111: one UMD file
# that defines the global THREE, so the page inlines it as a plain script; npm's builds are ES
# modules only and would need a bundler).
THREE_DIR = os.environ.get("FORMATION_THREE_DIR", "/usr/share/javascript/three")
THREE_FILES = ["three.min.js", "examples/js/controls/OrbitControls.js"]
HERE = os.path.dirname(os.path.abspath(__file__))


# ---------------------------------------------------------------------------------------------
# Numbers for people: three significant digits and a unit.

def significant(value, digits=3):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    if value == 0:
        return "0"
    text = f"{value:.{digits}g}"
    if "e" in text:  # 1.23e+04 reads worse than 12300
        exponent = int(text.split("e")[1])
        if -4 <= exponent < 7:
            decimals = digits - 1 - exponent
            text = f"{round(value, decimals):.{max(0, decimals)}f}"
    return text


def length(metres):
    if metres is None or not math.isfinite(metres):
        return "–"
    if abs(metres) < 1.0:
        return significant(metres * 1e3) + " mm"
    return significant(metres) + " m"


def seconds(value):
    return "–" if value is None else significant(value) + " s"


def percent(fraction):
    return "–" if fraction is None else significant(100.0 * fraction) + " %"


def angle(radians):
    if radians is None:
        return "–"
    return f"{significant(radians)} rad ({significant(math.degrees(radians))}°)"


def count(value):
    return "–" if value is None else str(int(value))


# ---------------------------------------------------------------------------------------------
# Pieces of the page.

def escape(text):
    return html.escape(str(text), quote=True)


def data_uri(path, mime):
    with open(path, "rb") as handle:
        return f"data:{mime};base64," + base64.b64encode(handle.read()).decode("ascii")


def time_axis(path):
    """Where a figure over time has its time axis (plot_run.py's PNG text chunk), or None."""
    from PIL import Image
    with Image.open(path) as image:
        text = image.info.get(TIME_AXIS_KEY)
    return json.loads(text) if text else None


def figure(path, caption, wide=False):
    if not os.path.exists(path):
        return ""
    kind = ' class="wide"' if wide else ""
    image = f'<img src="{data_uri(path, "image/png")}" alt="{escape(caption)}">'
    axis = time_axis(path)
    if axis:
        # The replay's time cursor runs over it, and a click seeks the replay.
        image = (f'<div class="timed" title="click to see this moment in the replay" '
                 f"data-time-axis='{escape(json.dumps(axis))}'>{image}</div>")
    return f"<figure{kind}>{image}<figcaption>{escape(caption)}</figcaption></figure>"


def small_jpeg_uri(path):
    """A frame downscaled to the strip's width, as a JPEG data URI (Pillow comes with matplotlib)."""
    from PIL import Image
    with Image.open(path) as image:
        image = image.convert("RGB")
        if image.width > STRIP_WIDTH:
            image = image.resize((STRIP_WIDTH, round(image.height * STRIP_WIDTH / image.width)),
                                 Image.LANCZOS)
        buffer = io.BytesIO()
        image.save(buffer, "JPEG", quality=82)
    return "data:image/jpeg;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def table(headers, rows, sort_keys=None):
    """A sortable table: rows of cell texts; sort_keys (same shape) give the numbers to sort by."""
    out = ['<table class="sortable"><thead><tr>']
    out += [f"<th>{escape(h)}</th>" for h in headers]
    out.append("</tr></thead><tbody>")
    for r, row in enumerate(rows):
        out.append("<tr>")
        for c, cell in enumerate(row):
            key = sort_keys[r][c] if sort_keys else None
            attribute = ""
            if isinstance(key, (int, float)) and math.isfinite(key):
                attribute = f' data-sort="{key!r}"'
            out.append(f"<td{attribute}>{cell}</td>")
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def frame_files(directory):
    if not os.path.isdir(directory):
        return []
    return sorted(os.path.join(directory, name) for name in os.listdir(directory)
                  if name.startswith("frame_") and name.endswith(".png"))


def frame_time(directory, index, count_, duration):
    """Frame j is at j / fps, the fps from the sequence's timing.json (else spread evenly)."""
    timing = os.path.join(directory, "timing.json")
    if os.path.exists(timing):
        fps = read_json(timing).get("fps")
        if fps:
            return index / fps
    return duration * index / max(1, count_ - 1)


def strip(strip_dir, duration):
    frames = frame_files(strip_dir)
    if not frames:
        return ""
    cells = []
    for index, path in enumerate(frames):
        t = frame_time(strip_dir, index, len(frames), duration)
        cells.append(f'<figure><img src="{small_jpeg_uri(path)}" alt="frame at t = {significant(t)} s">'
                     f"<figcaption>t = {significant(t)} s</figcaption></figure>")
    return '<h2>Frames</h2><div class="strip">' + "".join(cells) + "</div>"


def preview(directory, duration):
    """The run's own frames (DIR/frames, from --frames or `formation render`) with a slider,
    or an embedded video when ffmpeg made one."""
    videos = [os.path.join(d, name) for d in (directory, os.path.join(directory, "frames"))
              if os.path.isdir(d) for name in sorted(os.listdir(d)) if name.endswith(".mp4")]
    videos = [v for v in videos if os.path.getsize(v) <= MAX_VIDEO_BYTES]
    if videos:
        return ('<h2>Preview</h2><video controls muted src="' + data_uri(videos[0], "video/mp4") +
                '"></video>')
    frames = frame_files(os.path.join(directory, "frames"))
    if not frames:
        return ""
    stride = max(1, math.ceil(len(frames) / PREVIEW_FRAMES))
    chosen = list(range(0, len(frames), stride))
    images = "".join(
        f'<img src="{small_jpeg_uri(frames[i])}" alt="frame {i}"'
        f' data-t="{significant(frame_time(os.path.join(directory, "frames"), i, len(frames), duration))}"'
        f'{"" if k == 0 else " hidden"}>' for k, i in enumerate(chosen))
    return (f'<h2>Preview</h2><div class="preview">{images}<br>'
            f'<input type="range" min="0" max="{len(chosen) - 1}" value="0" aria-label="time">'
            f' <span class="preview-time">t = 0 s</span>'
            f' <span class="note">({len(chosen)} of the {len(frames)} frames in frames/)</span></div>')


def replay_section(replay_path, why_none):
    """The 3-D replay of REPLAY_JSON with its controls, or a line that says why there is none."""
    if not replay_path:
        return (f'<section id="replay-none"><h2>Replay</h2><p class="note">No replay: '
                f"{escape(why_none)}</p></section>")
    with open(replay_path, encoding="utf-8") as handle:
        replay = json.load(handle)
    # In a <script> element, "</" would end it early: JSON may write it as "<\/".
    text = json.dumps(replay, separators=(",", ":")).replace("</", "<\\/")
    runs = replay["runs"]
    stored = len(base64.b64decode(runs[0]["t"])) // 4
    logged = runs[0]["logged_samples"]
    thinned = ("every logged sample" if replay["stride"] == 1 else
               f"one logged sample in {replay['stride']} ({stored} of {logged}), "
               "interpolated between them")
    speeds = "".join(f'<option value="{v}"{" selected" if v == 1 else ""}>{label}×</option>'
                     for v, label in ((0.25, "¼"), (0.5, "½"), (1, "1"), (2, "2"), (4, "4"), (8, "8")))
    return f"""<section id="replay" class="replay">
<div class="replay-view"><canvas id="replay-canvas" hidden role="img" aria-label="3-D replay of the run: robots, trails, slot targets and links at the time shown below"></canvas><div id="replay-labels"></div>
<p id="replay-fallback" class="fallback" hidden></p><div id="replay-legend"></div></div>
<div class="replay-controls">
<button id="replay-play" type="button" aria-pressed="false">▶ play</button>
<button id="replay-back" type="button" title="one stored sample back (←)">◀ step</button>
<button id="replay-forward" type="button" title="one stored sample on (→)">step ▶</button>
<input id="replay-slider" type="range" min="0" max="0" step="0.01" value="0" aria-label="replay time">
<span class="clock">t = <span id="replay-time">0.00</span> s</span>
<label>speed <select id="replay-speed">{speeds}</select></label>
<label>camera <select id="replay-camera"><option value="top">top</option><option value="chase">chase</option><option value="orbit">orbit</option></select></label>
<label>robot <select id="replay-robot"></select></label>
<a id="replay-link" href="#t=0.00">link to this moment</a>
</div>
<p class="note">Keys: space plays and pauses, ← → step, ↑ ↓ change the speed, 1 2 3 the cameras
(top, chase, orbit: drag to turn, wheel or pinch to zoom). Click a figure to see that moment.
The replay holds {escape(thinned)}. Links: <code>#t=SECONDS&amp;camera=chase&amp;robot=NAME</code>.</p>
<script type="application/json" id="replay-data">{text}</script>
</section>"""


def replay_scripts():
    """three.js, its orbit controls and replay.js, inlined; three.js left out (and the replay
    saying why) when it is not installed."""
    scripts = []
    paths = [os.path.join(THREE_DIR, name) for name in THREE_FILES]
    if all(os.path.exists(path) for path in paths):
        for path in paths:
            with open(path, encoding="utf-8") as handle:
                scripts.append(handle.read())
    with open(os.path.join(HERE, "replay.js"), encoding="utf-8") as handle:
        scripts.append(handle.read())
    return "".join(f"<script>{script}</script>" for script in scripts)


def why_no_replay(run_dir):
    if not os.path.exists(os.path.join(run_dir, "trajectory.csv")):
        return ("the run logged no trajectory (trajectory.csv), only its summary; run it again "
                "with its trajectory logged (the default outputs) to watch it.")
    return "no replay data was made for this page (report.py run without --replay)."


def warnings_section(warnings, level=2):
    if not warnings:
        return ""
    return (f'<h{level}>Warnings</h{level}><ul class="warnings">' +
            "".join(f"<li>{escape(w)}</li>" for w in warnings) + "</ul>")


# ---------------------------------------------------------------------------------------------
# The three kinds of page.

def status_badge(status):
    kind = "ok" if status == "ok" else "bad"
    return f'<span class="badge {kind}">{escape(status)}</span>'


def run_result_line(summary):
    robots = summary["robots"]
    worst = max(robots, key=lambda r: r["final_error"] if r["final_error"] is not None else -1)
    settled = [r for r in robots if r["settling_time"] is not None]
    line = f"{summary['scene']} on the {summary['backend']} backend: "
    if summary["status"] == "ok" or not summary.get("message"):
        line += f"{summary['status']} at t = {significant(summary['simulated_time'])} s"
    else:  # the message says when
        line += summary["message"]
    line += (f"; {len(settled)} of {len(robots)} robots settled within 5 cm; "
             f"the largest final error is {length(worst['final_error'])} ({worst['name']})")
    return line + "."


def robot_table(summary, compact=False):
    """summary.json's per-robot table; compact (for side by side) keeps the results only."""
    headers = ["robot", "law", "follows", "distance", "angle", "final |e|",
               "rms |e|, last quarter", "settling time", "max |Vc|", "backwards", "V̄ sign flips"]
    rows, keys = [], []
    shown = [0, 1, 5, 6, 7, 9, 10] if compact else list(range(len(headers)))
    for r in summary["robots"]:
        distance = r["distance"] if isinstance(r["distance"], (int, float)) else None
        shape = r["distance"] if isinstance(r["distance"], str) else None
        # Summaries written before laws could be chosen ran the paper's.
        law = r.get("law", "sliding_mode")
        rows.append([escape(r["name"]), escape(law), escape(r["follows"] or "–"),
                     escape(shape) if shape else length(distance),
                     escape(r["angle"]) if isinstance(r["angle"], str) else angle(r["angle"]),
                     length(r["final_error"]), length(r["rms_error_last_quarter"]),
                     seconds(r["settling_time"]), significant(r["max_abs_v_cmd"]) + " m/s",
                     percent(r["backwards_fraction"]), count(r["vbar_sign_flips"])])
        keys.append([None, None, None, distance, None, r["final_error"], r["rms_error_last_quarter"],
                     r["settling_time"], r["max_abs_v_cmd"], r["backwards_fraction"],
                     r["vbar_sign_flips"]])
    return table([headers[c] for c in shown], [[row[c] for c in shown] for row in rows],
                 [[key[c] for c in shown] for key in keys])


def run_figures(directory, prefix=""):
    return '<div class="figures">' + "".join([
        figure(os.path.join(directory, "trajectories.png"), prefix + "paths and the formation at a few instants"),
        figure(os.path.join(directory, "formation_distances.png"), prefix + "distance to the followed robot (desired dotted)"),
        figure(os.path.join(directory, "formation_angles.png"), prefix + "angle in the followed robot's frame (desired dotted)"),
        figure(os.path.join(directory, "tracking_errors.png"), prefix + "tracking error |p − p_ref|"),
    ]) + "</div>"


def run_page(directory, strip_dir, replay):
    summary = read_json(os.path.join(directory, "summary.json"))
    title = f"{summary['scene']} [{summary['backend']}]"
    body = [f"<h1>{escape(title)} {status_badge(summary['status'])}</h1>",
            f'<p class="result">{escape(run_result_line(summary))}</p>',
            replay_section(replay, why_no_replay(directory)),
            f'<p class="meta">scene file {escape(summary.get("scene_file", "?"))}, '
            f'{escape(summary.get("scene_hash", ""))}; dt {significant(summary["dt"])} s, '
            f'{summary["steps"]} steps; formation {escape(summary.get("version", "?"))}</p>',
            warnings_section(summary.get("warnings", [])),
            "<h2>Robots</h2>", robot_table(summary),
            "<h2>Figures</h2>", run_figures(directory),
            strip(strip_dir, summary["simulated_time"]),
            preview(directory, summary["simulated_time"])]
    return title, body


def deviation_table(comparison):
    """The per-robot deviation of a comparison.json's second run from its first, and both runs'
    outcomes, as a sortable table."""
    first, second = comparison["first"], comparison["second"]
    headers = ["robot", "max Δpos", "rms Δpos", "final Δpos", "max Δθ (turned, unwrapped)",
               f"{first} final |e|", f"{second} final |e|", f"{first} settling", f"{second} settling",
               f"{second} backwards", f"{second} collisions"]
    rows, keys = [], []
    for r in comparison["robots"]:
        a, b = r[first], r[second]
        rows.append([escape(r["name"]), length(r["max_position_deviation"]),
                     length(r["rms_position_deviation"]), length(r["final_position_deviation"]),
                     angle(r["max_heading_deviation"]), length(a["final_error"]),
                     length(b["final_error"]), seconds(a["settling_time"]),
                     seconds(b["settling_time"]), percent(b["backwards_fraction"]),
                     count(b.get("collisions"))])
        keys.append([None, r["max_position_deviation"], r["rms_position_deviation"],
                     r["final_position_deviation"], r["max_heading_deviation"], a["final_error"],
                     b["final_error"], a["settling_time"], b["settling_time"],
                     b["backwards_fraction"], b.get("collisions")])
    return table(headers, rows, keys)


def compare_page(directory, strip_dir, replay):
    comparison = read_json(os.path.join(directory, "comparison.json"))
    first, second = comparison["first"], comparison["second"]
    further = further_backends(directory)
    backends = [first, second] + further
    summaries = {b: read_json(os.path.join(directory, b, "summary.json")) for b in backends}
    scene = summaries[first]["scene"]
    title = f"{scene}: {second} against {first}"
    differences = comparison.get("differences", [])
    model_against_engine = (summaries[first].get("physics_engine") is False and
                            summaries[second].get("physics_engine") is True)
    heading = (f"Where physics departs from the {first} model" if model_against_engine
               else f"Where {second} departs from {first}")
    if differences:
        top = (f"<h2>{escape(heading)}</h2><ul class=\"differences\">" +
               "".join(f"<li>{escape(d)}</li>" for d in differences) + "</ul>")
    else:
        top = f'<p class="agree">The two backends agree: no difference worth naming.</p>'
    # Further backends (comparison_<backend>.json), and the engines' verdict (engines.json).
    for backend in further:
        other = read_json(os.path.join(directory, f"comparison_{backend}.json"))
        sentences = other.get("differences", [])
        top += (f"<h2>Where {escape(other['second'])} departs from {escape(first)}</h2>" +
                ("<ul class=\"differences\">" + "".join(f"<li>{escape(d)}</li>" for d in sentences)
                 + "</ul>" if sentences else '<p class="agree">No difference worth naming.</p>'))
    engines_path = os.path.join(directory, "engines.json")
    if os.path.exists(engines_path):
        engines = read_json(engines_path)
        verdict = engines.get("sentences", [])
        top += (f"<h2>Physics or the engine? ({escape(', '.join(engines['engines']))})</h2>" +
                ("<ul class=\"differences\">" + "".join(f"<li>{escape(d)}</li>" for d in verdict)
                 + "</ul>" if verdict else
                 '<p class="agree">No engine departs in kind from the reference.</p>'))
        for between in engines.get("between", []):
            largest = max((r["max_position_deviation"] or 0.0 for r in between["robots"]), default=0.0)
            top += (f'<p class="meta">{escape(between["second"])} against {escape(between["first"])}: '
                    f"robots up to {length(largest)} apart</p>")
    side_by_side = "".join(
        f'<div class="side"><h3>{escape(b)} {status_badge(summaries[b]["status"])}</h3>'
        f'<p class="result">{escape(run_result_line(summaries[b]))}</p>'
        f"{robot_table(summaries[b], compact=True)}"
        + figure(os.path.join(directory, b, "trajectories.png"), f"{b}: paths and the formation")
        + figure(os.path.join(directory, b, "formation_distances.png"), f"{b}: distances (desired dotted)")
        + warnings_section(summaries[b].get("warnings", []), level=4) + "</div>"
        for b in backends)
    body = [f"<h1>{escape(title)}</h1>",
            f'<p class="meta">{comparison["samples_compared"]} logged samples compared</p>',
            replay_section(replay, why_no_replay(os.path.join(directory, second))), top,
            "<h2>Deviation between the backends</h2>",
            figure(os.path.join(directory, "deviation.png"), f"|p_{second} − p_{first}| per robot"),
            (f"<h3>{escape(second)} against {escape(first)}</h3>" if further else ""),
            deviation_table(comparison),
            "".join(f"<h3>{escape(b)} against {escape(first)}</h3>" + deviation_table(
                read_json(os.path.join(directory, f"comparison_{b}.json"))) for b in further),
            f'<h2>{"Both runs" if not further else "The runs"}, side by side</h2>'
            f'<div class="sides">{side_by_side}</div>',
            f"<h2>{'Both runs' if not further else 'The runs'} overlaid ({second} solid, {first} dashed"
            + "".join(f", {escape(b)} dash-dotted" for b in further) + ")</h2>",
            run_figures(directory),
            strip(strip_dir, summaries[first]["simulated_time"]),
            preview(directory, summaries[first]["simulated_time"])]
    return title, body


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def sweep_page(directory, out):
    sweep_name = "sweep"
    keys = []
    with open(os.path.join(directory, "sweep.yaml")) as handle:
        in_grid = False
        for line in handle:
            if line.startswith("name:"):
                sweep_name = line.split(":", 1)[1].strip().strip('"')
            in_grid = line.startswith(("grid:", "random:")) or (in_grid and line.startswith("  "))
            if in_grid and line.startswith("  ") and ":" in line and not line.startswith("    "):
                key = line.strip().split(":", 1)[0]
                if key not in ("samples", "seed"):
                    keys.append(key)
    results = read_csv(os.path.join(directory, "results.csv"))
    points = read_csv(os.path.join(directory, "points.csv"))
    keys = [k for k in keys if points and k in points[0]]
    failed = [r for r in results if r["status"] != "ok"]
    title = f"sweep {sweep_name}"
    cases = len({r["case"] for r in results})
    body = [f"<h1>{escape(title)}</h1>",
            f'<p class="result">{cases} cases, {len(results)} runs; {len(failed)} did not end ok.</p>']
    figures = sorted(name for name in os.listdir(directory)
                     if name.startswith("sweep_") and name.endswith(".png"))
    figures.sort(key=lambda name: (name != "sweep_success.png", "success" not in name, name))
    body.append("<h2>Figures</h2><div class=\"figures\">" + "".join(
        figure(os.path.join(directory, name), name[len("sweep_"):-len(".png")].replace("_", " "),
               wide=name == "sweep_success.png")
        for name in figures) + "</div>")
    headers = ["point", "backend"] + keys + ["samples", "success", "max final |e| (median)",
                                             "max settling (median)"]
    rows, sort = [], []
    for p in points:
        final = number(p.get("max_final_error.q50"))
        settle = number(p.get("max_settling_time.q50"))
        success = number(p.get("success_fraction"))
        rows.append([escape(p["point"]), escape(p["backend"])] + [escape(p[k]) for k in keys] +
                    [escape(p["samples"]), percent(success), length(final), seconds(settle)])
        sort.append([number(p["point"]), None] + [number(p[k]) for k in keys] +
                    [number(p["samples"]), success, final, settle])
    body += ["<h2>Points</h2>", table(headers, rows, sort)]

    def badness(row):
        error = number(row.get("max_final_error"))
        return (row["status"] == "ok", -(error if error is not None else math.inf))
    # The "compare" rows of a sweep on both backends have no errors of their own.
    ranked = [r for r in results if r["status"] != "ok" or number(r.get("max_final_error")) is not None]
    worst = sorted(ranked, key=badness)[:10]
    # Case directories are numbered with leading zeros (cases/007 of a thousand).
    cases_dir = os.path.join(directory, "cases")
    case_names = {str(int(name)): name for name in (os.listdir(cases_dir) if os.path.isdir(cases_dir) else [])
                  if name.isdigit()}
    headers = ["case", "backend"] + keys + ["status", "max final |e|", "max settling", "message"]
    rows, sort = [], []
    for r in worst:
        case = f"cases/{case_names.get(r['case'], r['case'])}/{r['backend']}"
        # Relative to where the page is, so that the sweep directory can move with it.
        href = os.path.relpath(os.path.join(directory, case), os.path.dirname(os.path.abspath(out)))
        # The case's own page (with its replay) once `formation report` has written one.
        page_there = os.path.exists(os.path.join(directory, case, "report.html"))
        target = f"{href}/report.html" if page_there else f"{href}/"
        link = (f'<a href="{escape(target)}">{escape(r["case"])}</a>'
                if os.path.isdir(os.path.join(directory, case)) else escape(r["case"]))
        rows.append([link, escape(r["backend"])] + [escape(r[k]) for k in keys] +
                    [status_badge(r["status"]), length(number(r.get("max_final_error"))),
                     seconds(number(r.get("max_settling_time"))), escape(r.get("message", ""))])
        sort.append([number(r["case"]), None] + [number(r[k]) for k in keys] +
                    [None, number(r.get("max_final_error")), number(r.get("max_settling_time")), None])
    body += ["<h2>Worst cases</h2>",
             '<p class="note">Runs that did not end ok first, then by the largest final error; '
             "each links to its directory, or to its page once written. A case's page, with its "
             "3-D replay when the sweep kept its logs (<code>outputs: logs</code>): "
             "<code>formation report DIR/cases/N/BACKEND</code>.</p>", table(headers, rows, sort)]
    return title, body


STYLE = """
body { font: 15px/1.45 system-ui, sans-serif; margin: 2em auto; max-width: 1280px; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; margin-bottom: .2em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ddd; }
.meta, .note { color: #666; font-size: .9em; }
.result { font-size: 1.1em; }
.badge { font-size: .6em; padding: .15em .5em; border-radius: .3em; vertical-align: middle; color: white; }
.badge.ok { background: #2e7d32; } .badge.bad { background: #c62828; }
.differences li { font-size: 1.05em; margin: .3em 0; } .agree { color: #2e7d32; font-size: 1.1em; }
.warnings li { color: #8a5300; }
table { border-collapse: collapse; margin: .6em 0; font-size: .9em; }
th, td { border: 1px solid #ddd; padding: .25em .6em; text-align: right; }
td { white-space: nowrap; }
th:first-child, td:first-child { text-align: left; }
th { background: #f4f4f4; cursor: pointer; user-select: none; }
th.asc::after { content: " ▲"; } th.desc::after { content: " ▼"; }
.figures { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; } figure img { max-width: 620px; width: 100%; border: 1px solid #eee; }
figure.wide { flex-basis: 100%; } figure.wide img { max-width: 100%; }
figcaption { color: #555; font-size: .85em; }
.strip { display: flex; flex-wrap: wrap; gap: .5em; } .strip img { width: 240px; }
.sides { display: flex; gap: 1.5em; } .side { flex: 1; min-width: 0; overflow-x: auto; }
.side figure img { max-width: 100%; }
.preview img { width: 640px; max-width: 100%; } .preview input { width: 640px; max-width: 100%; }
video { width: 640px; max-width: 100%; }
.timed { position: relative; display: block; max-width: 620px; cursor: crosshair; }
.timed img { display: block; }
.time-cursor { position: absolute; width: 2px; margin-left: -1px; background: rgba(200, 30, 30, .75);
  pointer-events: none; }
.replay-view { position: relative; background: #f2f2ee; border: 1px solid #ddd; min-height: 3em; }
.replay-view canvas { display: block; width: 100%; }
#replay-labels { position: absolute; inset: 0; pointer-events: none; overflow: hidden; }
#replay-labels span { position: absolute; font-size: 12px; color: #333; background: rgba(255,255,255,.6);
  padding: 0 .25em; border-radius: .2em; }
#replay-legend { position: absolute; top: .5em; right: .5em; background: rgba(255,255,255,.85);
  padding: .3em .6em; border-radius: .3em; font-size: .85em; display: flex; flex-direction: column; }
#replay-legend label { cursor: pointer; } .swatch { display: inline-block; width: .9em; height: .9em;
  margin: 0 .35em 0 .2em; vertical-align: -.1em; border-radius: .2em; }
.fallback { margin: 1em; color: #8a5300; }
.replay-controls { display: flex; flex-wrap: wrap; gap: .6em; align-items: center; margin: .5em 0; }
#replay-slider { flex: 1; min-width: 12em; } .clock { font-variant-numeric: tabular-nums; min-width: 7em; }
"""

SCRIPT = """
document.querySelectorAll('table.sortable th').forEach(function (th, column) {
  th.addEventListener('click', function () {
    var body = th.closest('table').tBodies[0];
    var ascending = !th.classList.contains('asc');
    th.parentNode.querySelectorAll('th').forEach(function (h) { h.classList.remove('asc', 'desc'); });
    th.classList.add(ascending ? 'asc' : 'desc');
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) {
      var x = a.cells[column], y = b.cells[column];
      var p = x.dataset.sort, q = y.dataset.sort;
      var order = (p !== undefined && q !== undefined) ? p - q
        : (p !== undefined) ? -1 : (q !== undefined) ? 1 : x.textContent.localeCompare(y.textContent);
      return ascending ? order : -order;
    });
    rows.forEach(function (row) { body.appendChild(row); });
  });
});
document.querySelectorAll('.preview').forEach(function (preview) {
  var images = preview.querySelectorAll('img');
  var slider = preview.querySelector('input');
  var label = preview.querySelector('.preview-time');
  slider.addEventListener('input', function () {
    images.forEach(function (image, i) { image.hidden = i != slider.value; });
    label.textContent = 't = ' + images[slider.value].dataset.t + ' s';
  });
});
"""


def page(title, body, replay=False):
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{escape(title)}</title><style>{STYLE}</style></head><body>"
            + "\n".join(part for part in body if part) +
            f"<script>{SCRIPT}</script>" + (replay_scripts() if replay else "") +
            "</body></html>\n")


def check_directory(directory):
    """Every log ends on a whole row and every summary is JSON, the logs the page does not
    show too: a page must not present a damaged run. Raises BadRunFile."""
    # The directory and, in a comparison, each backend's run directory.
    run_dirs = [directory] + [os.path.join(directory, name) for name in sorted(os.listdir(directory))
                              if os.path.exists(os.path.join(directory, name, "summary.json"))]
    extra = sorted(name for name in os.listdir(directory)
                   if name.startswith("comparison_") or name == "engines.json")
    for run_dir in run_dirs:
        for log in ["trajectory.csv", "tracker.csv", "perceived.csv", "comparison.csv"] + [
                name for name in extra if name.endswith(".csv")]:
            if os.path.exists(os.path.join(run_dir, log)):
                check_log_end(os.path.join(run_dir, log))
        for summary in ["summary.json", "comparison.json"] + [
                name for name in extra if name.endswith(".json")]:
            if os.path.exists(os.path.join(run_dir, summary)):
                read_json(os.path.join(run_dir, summary))


def main(argv):
    if len(argv) == 3 and argv[1] == "--check":
        check_directory(argv[2])
        return
    if len(argv) < 3 or len(argv) % 2 == 0:
        sys.exit(__doc__)
    directory, out = argv[1], argv[2]
    options = dict(zip(argv[3::2], argv[4::2]))
    if set(options) - {"--strip", "--replay"}:
        sys.exit(__doc__)
    strip_dir, replay = options.get("--strip", ""), options.get("--replay", "")
    check_directory(directory)
    if os.path.exists(os.path.join(directory, "comparison.json")):
        title, body = compare_page(directory, strip_dir, replay)
    elif os.path.exists(os.path.join(directory, "summary.json")):
        title, body = run_page(directory, strip_dir, replay)
    elif os.path.exists(os.path.join(directory, "results.csv")):
        title, body = sweep_page(directory, out)
    else:
        sys.exit(f"{directory}: not a run, comparison or sweep directory")
    temporary = out + ".tmp"
    with open(temporary, "w", encoding="utf-8") as handle:
        handle.write(page(title, body, replay=bool(replay)))
    os.replace(temporary, out)


if __name__ == "__main__":
    guarded(main, sys.argv)
