#!/usr/bin/python3
"""Opens an HTML page in headless Chromium and checks it as a reader's browser would.

Usage: browser_check.py PAGE.html SCREENSHOT.png

Talks to Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe: no port, no
third-party client). Prints a JSON verdict and exits 1 when any check fails:
  - every <img> decoded (complete, naturalWidth > 0) and there is at least one;
  - nothing but the page itself and data: URIs was requested (no network, no other file);
  - no console error, no uncaught exception, no error logged by the browser;
  - a click on a numeric column's header sorts the table (both ways), and the preview's slider
    shows another frame;
and writes a full-page screenshot (before any click).
"""
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

TIMEOUT = 60.0  # [s] for the whole check


class DevTools:
    def __init__(self, chromium, user_dir, extra_flags=(), timeout=TIMEOUT):
        commands_read, self.commands = os.pipe()
        self.replies, replies_write = os.pipe()
        # Chromium reads commands on fd 3 and writes replies on fd 4.
        self.process = subprocess.Popen(
            [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-extensions", "--disable-background-networking", "--disable-sync",
             "--disable-component-update", "--disable-default-apps", "--mute-audio",
             "--hide-scrollbars", f"--user-data-dir={user_dir}", "--remote-debugging-pipe",
             *extra_flags, "about:blank"],
            pass_fds=(3, 4), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            preexec_fn=lambda: (os.dup2(commands_read, 3), os.dup2(replies_write, 4)))
        os.close(commands_read)
        os.close(replies_write)
        self.buffer = b""
        self.next_id = 0
        self.events = []
        self.deadline = time.monotonic() + timeout

    def _read_message(self):
        while b"\0" not in self.buffer:
            if time.monotonic() > self.deadline:
                raise TimeoutError("Chromium did not answer in time")
            chunk = os.read(self.replies, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium closed the DevTools pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, session=None, **params):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self.commands, json.dumps(message).encode() + b"\0")
        while True:
            reply = self._read_message()
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]
            self.events.append(reply)

    def wait_for(self, method, timeout):
        end = min(self.deadline, time.monotonic() + timeout)
        for event in self.events:
            if event.get("method") == method:
                return event
        while time.monotonic() < end:
            event = self._read_message()
            self.events.append(event)
            if event.get("method") == method:
                return event
        raise TimeoutError(f"no {method} event")

    def close(self):
        try:
            self.call("Browser.close")
        except Exception:
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()


def open_session(tools, width, height):
    """A new tab with the domains the checks listen to, at a fixed viewport; its session id."""
    target = tools.call("Target.createTarget", url="about:blank")["targetId"]
    session = tools.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
    for domain in ("Page", "Runtime", "Log", "Network"):
        tools.call(domain + ".enable", session)
    tools.call("Emulation.setDeviceMetricsOverride", session, width=width, height=height,
               deviceScaleFactor=1, mobile=False)
    return session


def requests_and_errors(events, url):
    """What the page fetched besides itself (any #fragment) and data: URIs, and every console
    error, uncaught exception and error the browser logged, from the DevTools events."""
    requests, errors = [], []
    for event in events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Network.requestWillBeSent":
            requested = params["request"]["url"]
            if requested.split("#")[0] != url and not requested.startswith("data:"):
                requests.append(requested)
        elif method == "Runtime.consoleAPICalled" and params["type"] in ("error", "assert"):
            errors.append(" ".join(str(a.get("value", a.get("description", "")))
                                   for a in params["args"]))
        elif method == "Runtime.exceptionThrown":
            details = params["exceptionDetails"]
            errors.append(details.get("text", "exception") + " " +
                          str(details.get("exception", {}).get("description", "")))
        elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
            errors.append(params["entry"]["text"])
    return requests, errors


IMAGE_CHECK = """(() => {
  const images = Array.from(document.images);
  return JSON.stringify({
    images: images.length,
    undecoded: images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.alt || i.src.slice(0, 40)),
    height: Math.ceil(document.documentElement.scrollHeight),
    title: document.title,
  });
})()"""


# Then as a reader would use it: sort the first all-numeric column both ways, and move the
# preview's slider to its end. null where the page has no such table or preview.
INTERACTION_CHECK = """(() => {
  const result = {sorted: null, slider: null};
  const table = document.querySelector('table.sortable');
  if (table) {
    const headers = table.tHead.rows[0].cells;
    const column = c => Array.from(table.tBodies[0].rows).map(r => r.cells[c]);
    for (let c = 0; c < headers.length; ++c) {
      const cells = column(c);
      if (cells.length < 2 || !cells.every(x => x.dataset.sort !== undefined)) continue;
      headers[c].click();
      const up = column(c).map(x => parseFloat(x.dataset.sort));
      headers[c].click();
      const down = column(c).map(x => parseFloat(x.dataset.sort));
      result.sorted = up.every((v, i) => i == 0 || up[i - 1] <= v) &&
                      down.every((v, i) => i == 0 || down[i - 1] >= v) &&
                      up[0] < up[up.length - 1];
      break;
    }
  }
  const preview = document.querySelector('.preview');
  if (preview) {
    const slider = preview.querySelector('input');
    const images = preview.querySelectorAll('img');
    slider.value = images.length - 1;
    slider.dispatchEvent(new Event('input'));
    result.slider = images.length > 1 && !images[images.length - 1].hidden && images[0].hidden;
  }
  return JSON.stringify(result);
})()"""


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    page, screenshot = os.path.abspath(argv[1]), argv[2]
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print(json.dumps({"ok": False, "why": "chromium is not installed (apt-get install chromium)"}))
        return 1
    url = "file://" + page
    user_dir = tempfile.mkdtemp(prefix="report_chromium_")
    tools = DevTools(chromium, user_dir)
    try:
        session = open_session(tools, 1400, 900)
        tools.call("Page.navigate", session, url=url)
        tools.wait_for("Page.loadEventFired", TIMEOUT)
        facts = json.loads(tools.call("Runtime.evaluate", session, expression=IMAGE_CHECK,
                                      returnByValue=True)["result"]["value"])
        tools.call("Emulation.setDeviceMetricsOverride", session, width=1400,
                   height=min(16000, max(900, facts["height"])), deviceScaleFactor=1, mobile=False)
        shot = tools.call("Page.captureScreenshot", session, format="png",
                          captureBeyondViewport=True)["data"]
        with open(screenshot, "wb") as handle:
            handle.write(base64.b64decode(shot))
        used = json.loads(tools.call("Runtime.evaluate", session, expression=INTERACTION_CHECK,
                                     returnByValue=True)["result"]["value"])
        requests, errors = requests_and_errors(tools.events, url)
    finally:
        tools.close()
        shutil.rmtree(user_dir, ignore_errors=True)
    verdict = {"ok": (facts["images"] > 0 and not facts["undecoded"] and not requests and
                      not errors and used["sorted"] is not False and used["slider"] is not False),
               "images": facts["images"], "undecoded": facts["undecoded"], "requests": requests,
               "errors": errors, "sorted": used["sorted"], "slider": used["slider"],
               "title": facts["title"], "height": facts["height"]}
    print(json.dumps(verdict))
    return 0 if verdict["ok"] else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
