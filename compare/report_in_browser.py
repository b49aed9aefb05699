#!/usr/bin/env python3
"""Opens an fsiv report page in headless Chromium and checks what a reader sees.

    python3 compare/report_in_browser.py DIR/report.html [--png OUT.png] [--chromium PATH]

At two window widths (1400 and 900 px) every image of the page must have loaded and the
page must not scroll sideways (the images scale to the window). A probe script is added
to a copy of the page (DIR/.browser_check.html, removed after) and reports through the
DOM that Chromium dumps. --png saves a screenshot of the page at 1400 px. Exit codes:
0 the checks hold, 1 one failed (printed), 2 bad input, 77 no Chromium (Debian:
chromium), so that CTest skips.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

PROBE = """<script>
window.addEventListener('load', function () {
  var images = document.images, broken = 0;
  for (var i = 0; i < images.length; i++)
    if (!(images[i].complete && images[i].naturalWidth > 0)) broken++;
  var out = document.createElement('pre');
  out.id = 'browser-check';
  out.textContent = 'images=' + images.length + ' broken=' + broken + ' scroll=' +
      document.documentElement.scrollWidth + ' window=' + window.innerWidth;
  document.body.appendChild(out);
});
</script>"""

# Without the networking flags Chromium tries Google's hosts at every start (a closed
# network refuses them); as root it needs --no-sandbox.
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--virtual-time-budget=5000"]


def chromium(binary, profile, width, height, *args):
    cmd = [binary, *FLAGS, "--user-data-dir=" + profile, "--window-size=%d,%d" % (width, height), *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("page", help="report.html written by fsiv pair, converge or report")
    parser.add_argument("--png", help="save a screenshot of the page here")
    parser.add_argument("--chromium", default=shutil.which("chromium") or shutil.which("chromium-browser"))
    a = parser.parse_args()
    if not a.chromium:
        print("no Chromium found (Debian: apt-get install chromium): the browser check is skipped")
        return 77
    if not os.path.isfile(a.page):
        print("error: %s: no such page" % a.page, file=sys.stderr)
        return 2
    page = os.path.abspath(a.page)
    with open(page, encoding="utf-8") as f:
        html = f.read()
    if "</body>" not in html:
        print("error: %s has no </body>: not a report page" % a.page, file=sys.stderr)
        return 2
    probe = os.path.join(os.path.dirname(page), ".browser_check.html")
    failures = []
    with tempfile.TemporaryDirectory() as profile:
        try:
            with open(probe, "w", encoding="utf-8") as f:
                f.write(html.replace("</body>", PROBE + "</body>"))
            for width in (1400, 900):
                run = chromium(a.chromium, profile, width, 1000, "--dump-dom", "file://" + probe)
                m = re.search(r"images=(\d+) broken=(\d+) scroll=(\d+) window=(\d+)", run.stdout)
                if not m:
                    failures.append("at %d px the probe did not report (Chromium exit %d)" % (width, run.returncode))
                    continue
                images, broken, scroll, window = map(int, m.groups())
                print("%d px: %d images, %d broken; page %d px wide in a %d px window"
                      % (width, images, broken, scroll, window))
                if images == 0:
                    failures.append("at %d px the page shows no image" % width)
                if broken:
                    failures.append("at %d px %d of %d images did not load" % (width, broken, images))
                if scroll > window:
                    failures.append("at %d px the page scrolls sideways (%d px wide)" % (width, scroll))
        finally:
            if os.path.exists(probe):
                os.remove(probe)
        if a.png:
            shot = chromium(a.chromium, profile, 1400, 2200, "--screenshot=" + os.path.abspath(a.png), "file://" + page)
            if not os.path.isfile(a.png):
                failures.append("no screenshot written (Chromium exit %d)" % shot.returncode)
    for f in failures:
        print("FAILED: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
