#!/usr/bin/python3
"""Uses a report page's 3-D replay in headless Chromium as a reader would, and says what it saw.

Usage: replay_check.py PAGE.html OUT_PREFIX [--no-webgl] [--measure SECONDS]

Opens PAGE#t=2, then PAGE#t=40 (the fragment alone changes, as a link clicked on the page),
and checks, printing one JSON verdict (exit 1 when a check fails):
  - replay-time reads "2.00", then "40.00" (or the run's end when shorter);
  - the replay's pictures at the two moments differ, and each shows more than the floor
    (pixels of several colours), from screenshots of the canvas (OUT_PREFIX_t2.png, _t40.png);
  - each backend's legend switch hides it: the picture changes, and comes back when it is
    switched on again;
  - #t=10&camera=chase&robot=NAME (the last robot; half the run when shorter) chases it;
  - the keyboard: → steps one stored sample, space plays and pauses;
  - a click on a figure's time axis seeks the replay to that time;
  - no console error, no exception, nothing fetched but the page and data: URIs.
Facts for the caller: the drawn robots' models and colours (describe()), the page's size, how
long it took to open. --no-webgl starts Chromium without WebGL: then the replay must say so in
its place while the slider, replay-time and cursors still work (as on a page written where
three.js was not installed). --measure plays the replay at
1× for SECONDS and reports the frames drawn per second (a benchmark's number, never a test's).
"""
import base64
import io
import json
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser_check import DevTools, open_session, requests_and_errors  # noqa: E402

WIDTH, HEIGHT = 1400, 1000
TIMEOUT = 300.0  # [s] for the whole check: a slow machine is slow, not wrong


def evaluate(tools, session, expression):
    reply = tools.call("Runtime.evaluate", session, expression=expression, returnByValue=True,
                       awaitPromise=True)
    if "exceptionDetails" in reply:
        raise RuntimeError(f"{expression[:60]}: {reply['exceptionDetails']}")
    return reply["result"].get("value")


# Resolves after two animation frames: what the replay drew for the last change is on screen.
SETTLE = "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))"


def follow_link(tools, session, fragment, reached):
    """Sets the page's fragment, as a link on the page would, and waits until the replay has
    read it (`reached`, a JS condition; hashchange comes as a task of its own) and drawn it."""
    evaluate(tools, session, f"""new Promise(resolve => {{
      location.hash = {json.dumps(fragment)};
      const start = performance.now();
      (function wait() {{
        if ({reached} || performance.now() - start > 60000) resolve(true);
        else setTimeout(wait, 10);
      }})();
    }})""")
    evaluate(tools, session, SETTLE)


def canvas_picture(tools, session, path):
    """A screenshot of the replay's canvas, saved to `path`; returns its pixels (Pillow)."""
    from PIL import Image
    evaluate(tools, session, "document.getElementById('replay').scrollIntoView(); true")
    evaluate(tools, session, SETTLE)
    rect = evaluate(tools, session, """(() => {
      const r = document.getElementById('replay-canvas').getBoundingClientRect();
      return {x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height};
    })()""")
    shot = tools.call("Page.captureScreenshot", session, format="png",
                      clip=dict(rect, scale=1), captureBeyondViewport=True)["data"]
    raw = base64.b64decode(shot)
    with open(path, "wb") as handle:
        handle.write(raw)
    return Image.open(io.BytesIO(raw)).convert("RGB")


def difference(a, b):
    """The fraction of pixels that differ by more than a little in any channel."""
    if a.size != b.size:
        return 1.0
    from PIL import ImageChops
    changed = ImageChops.difference(a, b).convert("L").point(lambda v: 255 if v > 24 else 0)
    return sum(1 for v in changed.getdata() if v) / (a.size[0] * a.size[1])


def colours(image):
    """How many distinct colours (quantised to 32 levels a channel) cover 0.05 % of the picture."""
    counts = {}
    for r, g, b in image.resize((image.size[0] // 2, image.size[1] // 2)).getdata():
        key = (r >> 3, g >> 3, b >> 3)
        counts[key] = counts.get(key, 0) + 1
    total = sum(counts.values())
    return sum(1 for c in counts.values() if c > 0.0005 * total)


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    page, prefix = os.path.abspath(argv[1]), argv[2]
    no_webgl = "--no-webgl" in argv
    measure = float(argv[argv.index("--measure") + 1]) if "--measure" in argv else 0.0
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print(json.dumps({"ok": False, "why": "chromium is not installed (apt-get install chromium)"}))
        return 1
    url = "file://" + page
    user_dir = tempfile.mkdtemp(prefix="replay_chromium_")
    tools = DevTools(chromium, user_dir, ["--disable-3d-apis", "--disable-webgl"] if no_webgl else [],
                     timeout=TIMEOUT)
    checks, facts = {}, {"page_bytes": os.path.getsize(page)}
    try:
        session = open_session(tools, WIDTH, HEIGHT)
        started = time.monotonic()
        tools.call("Page.navigate", session, url=url + "#t=2")
        tools.wait_for("Page.loadEventFired", TIMEOUT)
        evaluate(tools, session, SETTLE)
        facts["open_seconds"] = round(time.monotonic() - started, 3)
        replay = evaluate(tools, session, "typeof formationReplay === 'object'")
        checks["replay_present"] = bool(replay)
        if not replay:
            raise RuntimeError("the page has no replay (window.formationReplay)")
        facts.update(evaluate(tools, session, """({webgl: formationReplay.webgl,
            end: formationReplay.end, stride: formationReplay.stride,
            samples: formationReplay.samples, describe: formationReplay.describe(),
            fallback: document.getElementById('replay-fallback').hidden ? null :
                      document.getElementById('replay-fallback').textContent})"""))
        end = facts["end"]
        later = min(40.0, end)
        first_time = evaluate(tools, session, "document.getElementById('replay-time').textContent")
        checks["time_from_fragment"] = first_time == "2.00"
        facts["replay_time_at_2"] = first_time
        if facts["webgl"]:
            first = canvas_picture(tools, session, prefix + "_t2.png")
        follow_link(tools, session, f"t={later:g}",
                    f"document.getElementById('replay-time').textContent == '{later:.2f}'")
        second_time = evaluate(tools, session, "document.getElementById('replay-time').textContent")
        checks["time_from_new_fragment"] = second_time == f"{later:.2f}"
        facts["replay_time_later"] = second_time
        checks["slider_follows"] = abs(float(evaluate(
            tools, session, "document.getElementById('replay-slider').value")) - later) < 0.01
        if facts["webgl"]:
            second = canvas_picture(tools, session, prefix + f"_t{later:g}.png")
            facts["moments_differ"] = round(difference(first, second), 4)
            facts["colours"] = [colours(first), colours(second)]
            checks["moments_differ"] = facts["moments_differ"] > 0.002
            checks["pictures_show_things"] = min(facts["colours"]) >= 5
            # Each backend's switch hides it, and brings it back.
            toggled = {}
            for run in facts["describe"]:
                name = run["name"]
                evaluate(tools, session, f"document.querySelector('#replay-legend input[data-run=\"{name}\"]').click(); true")
                hidden = canvas_picture(tools, session, prefix + f"_without_{name}.png")
                gone = evaluate(tools, session, "formationReplay.describe().filter(r => r.name == " +
                                json.dumps(name) + ")[0].visible")
                evaluate(tools, session, f"document.querySelector('#replay-legend input[data-run=\"{name}\"]').click(); true")
                back = canvas_picture(tools, session, prefix + "_back.png")
                toggled[name] = {"changed": round(difference(second, hidden), 4),
                                 "restored": round(difference(second, back), 4),
                                 "reported_hidden": gone is False}
                os.remove(prefix + "_back.png")
            facts["legend"] = toggled
            checks["legend_toggles_each_backend"] = bool(toggled) and all(
                t["changed"] > 0.00005 and t["restored"] < 0.0005 and t["reported_hidden"]
                for t in toggled.values())
        else:
            checks["says_why_no_replay"] = bool(facts["fallback"]) and (
                "WebGL" in facts["fallback"] or "three.js was not installed" in facts["fallback"])
        # The chase camera of the last robot, from a link.
        last = evaluate(tools, session, "document.getElementById('replay-robot').lastChild.textContent")
        middle = round(min(10.0, end / 2), 2)  # with room to step and play on
        follow_link(tools, session, f"t={middle:g}&camera=chase&robot={last}",
                    "formationReplay.camera() == 'chase'")
        chase = evaluate(tools, session, "[formationReplay.camera(), formationReplay.robot(), "
                                         "document.getElementById('replay-time').textContent]")
        checks["camera_from_fragment"] = chase == ["chase", last, f"{middle:.2f}"]
        if facts["webgl"]:
            canvas_picture(tools, session, prefix + "_chase.png")
        follow_link(tools, session, f"t={middle:g}&camera=top", "formationReplay.camera() == 'top'")

        # The keyboard, as a reader presses the keys.
        def press(key, code, text=None):
            for kind in ("keyDown", "keyUp"):
                params = {"type": kind, "key": key, "code": code,
                          "windowsVirtualKeyCode": {"Space": 32, "ArrowRight": 39}[code]}
                if text and kind == "keyDown":
                    params["text"] = text
                tools.call("Input.dispatchKeyEvent", session, **params)
        before = evaluate(tools, session, "formationReplay.time()")
        press("ArrowRight", "ArrowRight")
        stepped = evaluate(tools, session, "formationReplay.time()")
        facts["step"] = [before, stepped]
        checks["arrow_steps_one_sample"] = stepped > before and stepped - before < 2.0
        # Space plays and space pauses (the handler runs before the key event returns), and
        # playing moves the clock: waited for until it has, however slow the machine.
        press(" ", "Space", " ")
        playing = evaluate(tools, session, "formationReplay.playing()")
        press(" ", "Space", " ")
        paused = evaluate(tools, session, "formationReplay.playing()")
        press(" ", "Space", " ")
        moved = evaluate(tools, session, f"""new Promise(resolve => {{
          const start = performance.now();
          (function wait() {{
            if (formationReplay.time() > {stepped!r}) resolve(true);
            else if (performance.now() - start > 60000) resolve(false);
            else setTimeout(wait, 20);
          }})();
        }})""")
        evaluate(tools, session, "formationReplay.pause(); true")
        facts["space"] = [playing, paused, moved]
        checks["space_plays_and_pauses"] = playing is True and paused is False and moved is True
        # A click on the middle of a figure's time axis.
        target_click = evaluate(tools, session, """(() => {
          const box = document.querySelector('[data-time-axis]');
          if (!box) return null;
          box.scrollIntoView({block: 'center'});
          const axis = JSON.parse(box.dataset.timeAxis), r = box.getBoundingClientRect();
          const x = r.left + r.width * (axis.left + axis.right) / 2;
          const y = r.top + r.height * (axis.top + axis.bottom) / 2;
          return {x: x, y: y, t: (axis.t0 + axis.t1) / 2};
        })()""")
        if target_click:
            for kind in ("mousePressed", "mouseReleased"):
                tools.call("Input.dispatchMouseEvent", session, type=kind, x=target_click["x"],
                           y=target_click["y"], button="left", clickCount=1)
            clicked = evaluate(tools, session, "formationReplay.time()")
            facts["figure_click"] = [target_click["t"], clicked]
            expected = min(max(target_click["t"], 0.0), end)
            checks["figure_click_seeks"] = abs(clicked - expected) < 0.02 * max(1.0, end)
        if measure > 0 and facts["webgl"]:
            facts["fps"] = evaluate(tools, session, f"""new Promise(resolve => {{
              formationReplay.seek(0);
              const frames = formationReplay.frames(), start = performance.now();
              formationReplay.play(1);
              setTimeout(() => {{
                formationReplay.pause();
                resolve((formationReplay.frames() - frames) * 1000 / (performance.now() - start));
              }}, {measure * 1000:.0f});
            }})""")
        requests, errors = requests_and_errors(tools.events, url)
        facts["requests"], facts["errors"] = requests, errors
        checks["nothing_fetched"] = not requests
        checks["no_errors"] = not errors
    except Exception as error:  # the verdict says what went wrong, as a failed check
        checks["ran"] = False
        facts["why"] = f"{type(error).__name__}: {error}"
    finally:
        tools.close()
        shutil.rmtree(user_dir, ignore_errors=True)
    verdict = {"ok": all(checks.values()), "checks": checks, "facts": facts}
    print(json.dumps(verdict))
    return 0 if verdict["ok"] else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
