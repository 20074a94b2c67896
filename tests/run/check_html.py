#!/usr/bin/env python3
"""The HTML reports, loaded in a real browser (Debian's chromium, headless).

check_html.py REEMVS SOURCE_DIR SCREENSHOT_DIR

A short run with video and a small campaign (tests/run/failure_causes.yaml,
reported with its plots) are written; each index.html is loaded from disk in
chromium, whose DOM after the page's script has run is checked: every image
loaded (the page counts them on <body>), the campaign's table has one row per
draw, every link resolves to a file beside the page (or an id in it), the run's
video is there.  A screenshot of each page is saved in SCREENSHOT_DIR.  Then a
plot is deleted and the page must say so: the check is one that can fail."""
import html.parser
import json
import os
import shutil
import subprocess
import sys
import tempfile

REEMVS, SRC, SHOTS = sys.argv[1], sys.argv[2], sys.argv[3]
CHROMIUM = shutil.which("chromium")
# ctest counts this exit status as skipped (SKIP_RETURN_CODE): tools/test.sh
# installs chromium; a bare `ctest` on a machine without it has no browser.
SKIP = 77
if not CHROMIUM:
    print("chromium is not installed (tools/test.sh installs it): skipped")
    sys.exit(SKIP)
# Seconds chromium may take for one page: it starts in 1-3 s here.
BROWSER_TIMEOUT_S = 120


class Dom(html.parser.HTMLParser):
    """What the checks need of a page: body attributes, images, links, ids, table rows."""

    def __init__(self):
        super().__init__()
        self.body, self.imgs, self.links, self.ids, self.videos, self.missing = {}, [], [], set(), [], 0
        self.draw_rows, self._in_draws, self._in_tbody, self._in_missing = 0, False, False, False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "body":
            self.body = a
        elif tag == "img":
            self.imgs.append(a.get("src"))
        elif tag == "a" and "href" in a:
            self.links.append(a["href"])
        elif tag == "video":
            self.videos.append(a.get("src"))
        elif tag == "table" and a.get("id") == "draws":
            self._in_draws = True
        elif tag == "tbody" and self._in_draws:
            self._in_tbody = True
        elif tag == "tr" and self._in_tbody:
            self.draw_rows += 1
        elif tag == "p" and a.get("class") == "missing":
            self.missing += 1

    def handle_endtag(self, tag):
        if tag == "table":
            self._in_draws = self._in_tbody = False


def load(page, profile, shot=None):
    """The page's DOM after its script ran, as chromium serialises it."""
    common = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", f"--user-data-dir={profile}",
              "--virtual-time-budget=10000"]
    url = "file://" + os.path.abspath(page)
    r = subprocess.run(common + ["--dump-dom", url], capture_output=True, text=True, timeout=BROWSER_TIMEOUT_S)
    assert r.returncode == 0 and "<body" in r.stdout, f"chromium failed on {page}: {r.stderr[-2000:]}"
    if shot:
        subprocess.run(common + ["--window-size=1200,1800", f"--screenshot={shot}", url], capture_output=True,
                       timeout=BROWSER_TIMEOUT_S, check=True)
        assert os.path.getsize(shot) > 10000, f"screenshot {shot} is empty"
    d = Dom()
    d.feed(r.stdout)
    return d


def static_images(page):
    d = Dom()
    with open(page, encoding="utf-8") as f:
        d.feed(f.read())
    return d.imgs


def check_page(page, dom, what):
    base = os.path.dirname(page)
    assert dom.body.get("data-ready") == "1", f"{what}: the page's script did not run: {dom.body}"
    n = len(static_images(page))
    assert n > 0 and dom.body.get("data-images-loaded") == str(n) and dom.body.get("data-images-broken") == "0", \
        f"{what}: {dom.body} for {n} images"
    for href in dom.links:
        if href.startswith("#"):
            assert href[1:] in dom.ids, f"{what}: link {href} names no element"
        else:
            assert "://" not in href and not href.startswith("/"), f"{what}: link {href} leaves the directory"
            assert os.path.isfile(os.path.join(base, href)), f"{what}: link {href} resolves to no file"


with tempfile.TemporaryDirectory() as tmp:
    os.makedirs(SHOTS, exist_ok=True)
    profile = os.path.join(tmp, "profile")
    run_dir = os.path.join(tmp, "run")
    r = subprocess.run([REEMVS, "run", os.path.join(SRC, "scenarios/pregrasp.yaml"), "--out", run_dir, "--video",
                        "--duration", "2", "--quiet"], capture_output=True, text=True)
    assert r.returncode in (0, 1), r.stderr
    page = os.path.join(run_dir, "index.html")
    dom = load(page, profile, os.path.join(SHOTS, "run_index.png"))
    check_page(page, dom, "run page")
    assert dom.videos == ["video.mp4"] and os.path.getsize(os.path.join(run_dir, "video.mp4")) > 0, dom.videos
    assert len(dom.imgs) == 4, dom.imgs  # the four plots
    print(f"run page: {len(dom.imgs)} plots loaded, the video, {len(dom.links)} links resolve")

    camp = os.path.join(tmp, "c")
    for args in (["sweep", os.path.join(SRC, "tests/run/failure_causes.yaml"), "--out", camp, "--quiet", "-j", "2"],
                 ["report", camp]):
        r = subprocess.run([REEMVS, *args], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    with open(os.path.join(camp, "summary.json")) as f:
        draws = len(json.load(f)["draws"])
    page = os.path.join(camp, "index.html")
    dom = load(page, profile, os.path.join(SHOTS, "campaign_index.png"))
    check_page(page, dom, "campaign page")
    assert dom.draw_rows == draws == 6, f"{dom.draw_rows} rows in the draws table for {draws} draws"
    run_links = [h for h in dom.links if h.startswith("runs/") and h.endswith("/index.html")]
    assert len(run_links) == draws, run_links
    print(f"campaign page: {len(dom.imgs)} plots loaded, {dom.draw_rows} draws, {len(dom.links)} links resolve")

    # A missing plot is said in place, and counted: the check above can fail.
    os.remove(os.path.join(camp, "plots", "per_factor.png"))
    dom = load(page, profile)
    assert dom.body.get("data-images-broken") == "1" and dom.missing == 1, dom.body
    print("a deleted plot: the page says it is missing")
