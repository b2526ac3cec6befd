#!/usr/bin/env python3
"""A small DevTools-protocol driver for the browser tests (standard library only).

Starts headless Chromium with --remote-debugging-pipe (the protocol on file descriptors 3 and
4, no port), opens URL, waits until the page's body has the attribute `data-replay`, evaluates
the JavaScript expression in the file EXPRESSION (a promise is awaited), optionally saves a
screenshot, and prints one JSON object:

  {"result": <the expression's value>, "console": [{"type", "text"}], "exceptions": [text],
   "log": [{"level", "source", "text", "url"}], "requests": [url]}

`requests` are the URLs of every request the page made (Network.requestWillBeSent), the page's
own file among them; `console` every console call, `log` the browser's log entries (failed
loads, refused content), `exceptions` uncaught script errors.

Usage: cdp.py CHROMIUM URL EXPRESSION_FILE [SCREENSHOT.png] [--width W --height H]
"""

import base64
import fcntl
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


class Browser:
    def __init__(self, chromium, width, height, profile):
        # The pipe ends the browser uses, moved to descriptors 3 (it reads) and 4 (it writes).
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()

        def child_fds():
            # Above 4 first, so that neither dup2 below closes the other's source.
            high_r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            high_w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(high_r, 3)
            os.dup2(high_w, 4)

        args = [
            chromium,
            "--headless",
            "--no-sandbox",
            # Software WebGL: recent Chromium has no automatic fallback without a GPU.
            "--enable-unsafe-swiftshader",
            "--use-angle=swiftshader",
            "--remote-debugging-pipe",
            "--disable-quic",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            "--disable-default-apps",
            "--hide-scrollbars",
            "--window-size=%d,%d" % (width, height),
            "--user-data-dir=" + profile,
            "about:blank",
        ]
        self.proc = subprocess.Popen(
            args,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            close_fds=False,
            preexec_fn=child_fds,
        )
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []
        self.session = None

    def send(self, method, params=None, session=True, timeout=60):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            message["sessionId"] = self.session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.time() + timeout
        while time.time() < deadline:
            reply = self.read()
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError("%s: %s" % (method, reply["error"]))
                return reply.get("result", {})
            self.events.append(reply)
        raise TimeoutError(method)

    def read(self):
        while b"\0" not in self.buffer:
            chunk = os.read(self.from_browser, 1 << 20)
            if not chunk:
                raise RuntimeError("the browser closed the pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def close(self):
        try:
            self.send("Browser.close", session=False, timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def evaluate(browser, expression):
    r = browser.send(
        "Runtime.evaluate",
        {"expression": expression, "awaitPromise": True, "returnByValue": True},
    )
    if "exceptionDetails" in r:
        raise RuntimeError("evaluation failed: %s" % json.dumps(r["exceptionDetails"]))
    return r["result"].get("value")


def main():
    args = sys.argv[1:]
    width, height = 1280, 720
    if "--width" in args:
        i = args.index("--width")
        width = int(args[i + 1])
        del args[i : i + 2]
    if "--height" in args:
        i = args.index("--height")
        height = int(args[i + 1])
        del args[i : i + 2]
    chromium, url, expression_file = args[:3]
    screenshot = args[3] if len(args) > 3 else None
    with open(expression_file) as f:
        expression = f.read()
    profile = tempfile.mkdtemp(prefix="spacearm-cdp-")
    browser = Browser(chromium, width, height, profile)
    try:
        targets = browser.send("Target.getTargets", session=False)["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        browser.session = browser.send(
            "Target.attachToTarget",
            {"targetId": page["targetId"], "flatten": True},
            session=False,
        )["sessionId"]
        for domain in ["Runtime", "Log", "Network", "Page"]:
            browser.send(domain + ".enable")
        browser.send("Page.navigate", {"url": url})
        deadline = time.time() + 60
        while True:
            state = evaluate(
                browser, "document.body ? document.body.getAttribute('data-replay') : null"
            )
            if state:
                break
            if time.time() > deadline:
                raise TimeoutError("the page did not set data-replay within 60 s")
            time.sleep(0.2)
        result = evaluate(browser, expression)
        if screenshot:
            shot = browser.send("Page.captureScreenshot", {"format": "png"})
            with open(screenshot, "wb") as f:
                f.write(base64.b64decode(shot["data"]))
        # Let late events (failed loads, console calls) arrive.
        evaluate(browser, "new Promise((r) => setTimeout(r, 300))")
        report = {"result": result, "console": [], "exceptions": [], "log": [], "requests": []}
        for e in browser.events:
            method, params = e.get("method"), e.get("params", {})
            if method == "Runtime.consoleAPICalled":
                text = " ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", []))
                report["console"].append({"type": params.get("type"), "text": text})
            elif method == "Runtime.exceptionThrown":
                d = params.get("exceptionDetails", {})
                report["exceptions"].append(
                    d.get("exception", {}).get("description") or d.get("text", "")
                )
            elif method == "Log.entryAdded":
                entry = params.get("entry", {})
                report["log"].append(
                    {k: entry.get(k, "") for k in ["level", "source", "text", "url"]}
                )
            elif method == "Network.requestWillBeSent":
                report["requests"].append(params.get("request", {}).get("url", ""))
        print(json.dumps(report))
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    main()
