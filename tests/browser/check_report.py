#!/usr/bin/python3
"""Opens kneexo report pages in headless Chromium (Selenium + chromedriver,
Debian's chromium, chromium-driver and python3-selenium) and checks them
structurally (issue 15):

  - the page loads with no console errors (the browser log, SEVERE);
  - every number of run.json's summary appears in the element with its
    data-key, as printed (6 significant digits), and the status as well;
  - every figure canvas (canvas.kxfig) was drawn (data-drawn) and is not
    blank: it has pixels other than its white background; every still
    (img.kx-still) decoded;
  - a 1280x800 screenshot is not blank: decoded in the browser, at least
    SHOT_MIN_NONBG of its pixels unlike its background and SHOT_MIN_COLOURS
    distinct colours (the thresholds and why: above screenshot_stats).

A study's page (--study) is checked against its study.sqlite instead: every
number with a data-key as the database has it (summary columns per variant,
status counts, factor levels), the worst-case tables in the database's
order, the stops listed, every link to a run's report leading to a file, and
every figure of the page's menu drawn against every factor with one point
per variant that has the figure.

usage: check_report.py [--bench] [--patient] [--shot FILE.png] PAGE.html [RUN_DIR ...]
       check_report.py --study [--bench] [--shot FILE.png] PAGE.html STUDY_DIR
       check_report.py --batch FILE     one page a line (the arguments above),
                                        all in one browser session
One RUN_DIR: a run's page; several: a comparison (keys run1., run2., ...);
--patient: a patient's page, RUN_DIRs in the page's order (it shows five
totals a run, no phases, no status key).
--bench prints the page's own load time (performance measure kx-load).
Exit 0 when every check passes, 1 otherwise (each failure on stderr).
"""
import json
import math
import os
import shutil
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

FAILS = []


def fail(msg):
    FAILS.append(msg)
    print("FAIL: " + msg, file=sys.stderr)


def summary_numbers(js, nested=True):
    """(data-key, value) for every number of the summary (and the stop):
    the phases' and the total's numbers and those of their nested objects
    (Bullet vs reference, the forward reference of the force modes, the
    peak reference force), the drive's (summary.drive: "drive.KEY") and the
    control's gains per phase ("control.phases[i].KEY").  nested=False: the
    top-level numbers and the Bullet-vs-reference errors only (what a
    comparison page shows)."""
    out = []
    summ = js.get("summary", {})

    def walk(prefix, obj):
        for k, v in obj.items():
            if isinstance(v, bool):
                continue
            if isinstance(v, (int, float)):
                out.append((prefix + k, float(v)))
            elif isinstance(v, dict) and (nested or k == "bullet_vs_reference_error_pct"):
                for kk, vv in v.items():
                    if isinstance(vv, (int, float)) and not isinstance(vv, bool):
                        out.append((prefix + k + "." + kk, float(vv)))
    if "total" in summ:
        walk("total.", summ["total"])
    for i, ph in enumerate(summ.get("phases", [])):
        walk("phases[%d]." % i, ph)
    if nested and isinstance(summ.get("drive"), dict):
        walk("drive.", summ["drive"])
    if nested and isinstance(js.get("control"), dict):
        for i, ph in enumerate(js["control"].get("phases", [])):
            if "guidance" in ph:
                walk("control.phases[%d]." % i, ph)
    if isinstance(js.get("safety_stop"), dict):
        out.append(("safety_stop.t_s", float(js["safety_stop"]["t_s"])))
    return out


def driver():
    opts = webdriver.ChromeOptions()
    opts.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    prof = tempfile.mkdtemp(prefix="kxchrome.")
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic",
              "--no-first-run", "--disable-background-networking",
              "--disable-component-update", "--disable-sync",
              "--disable-dev-shm-usage", "--window-size=1280,800",
              "--hide-scrollbars", "--user-data-dir=" + prof):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    svc = Service(shutil.which("chromedriver") or "/usr/bin/chromedriver")
    return webdriver.Chrome(service=svc, options=opts), prof


def study_checks(drv, page, sdir):
    """A study's page against its study.sqlite (read-only)."""
    import sqlite3
    db = sqlite3.connect("file:%s?mode=ro" % os.path.join(os.path.abspath(sdir), "study.sqlite"),
                         uri=True)
    q = lambda sql, *a: db.execute(sql, a).fetchall()
    cols = [r[1] for r in q("PRAGMA table_info(summary)")]
    items = drv.execute_script(
        "var o = []; document.querySelectorAll('[data-key]').forEach("
        "function (e) { o.push([e.getAttribute('data-key'), e.textContent]); }); return o;")
    checked = 0

    def same(key, t, v):
        nonlocal checked
        checked += 1
        if v is None:
            if t != "\u2013":
                fail("%s: %s shows %r, the database has NULL" % (page, key, t))
            return
        try:
            got = float(t.replace("\u2212", "-"))
        except ValueError:
            fail("%s: %s shows %r, the database has %r" % (page, key, t, v))
            return
        if float("%.6g" % v) != got:
            fail("%s: %s shows %s, the database has %r" % (page, key, t, v))
    for key, t in items:
        if key.startswith("v") and "." in key:
            vid, c = key[1:].split(".", 1)
            vid = int(vid)
            if c in cols:
                r = q("SELECT %s FROM summary WHERE variant_id = ?" % c, vid)
            elif c == "peak_knee_deg":
                r = q("SELECT MAX(knee_hi_deg) FROM phases WHERE variant_id = ?", vid)
            elif c == "wall_time_s":
                r = q("SELECT wall_time_s FROM runs WHERE variant_id = ?", vid)
            else:
                fail("%s: unknown data-key %s" % (page, key))
                continue
            same(key, t, r[0][0] if r else None)
        elif key.startswith("count."):
            st = key[6:]
            if st == "not run":
                n = q("SELECT COUNT(*) FROM variants WHERE variant_id NOT IN "
                      "(SELECT variant_id FROM runs)")[0][0]
            else:
                n = q("SELECT COUNT(*) FROM runs WHERE status = ?", st)[0][0]
            same(key, t, n)
        elif key.startswith("factor["):
            k = int(key[7:key.index("]")])
            lv = q("SELECT levels FROM factors ORDER BY factor, rowid")
            same(key, t, lv[k][0] if k < len(lv) else None)
        elif key == "variants":
            same(key, t, q("SELECT COUNT(*) FROM variants")[0][0])
        else:
            fail("%s: unknown data-key %s" % (page, key))
    if checked < 10:
        fail("%s: only %d numbers to compare with the database" % (page, checked))

    def rows(tid):
        return drv.execute_script(
            "var t = document.getElementById(arguments[0]); if (!t) return null; var o = [];"
            "t.querySelectorAll('tr[data-variant]').forEach(function (r) {"
            " o.push(+r.getAttribute('data-variant')); }); return o;", tid)
    for tid, sql in (("kx-worst-peak", "SELECT variant_id FROM summary WHERE peak_force_N IS NOT NULL "
                      "ORDER BY peak_force_N DESC, variant_id LIMIT 10"),
                     ("kx-worst-margin", "SELECT variant_id FROM summary WHERE margin_N IS NOT NULL "
                      "ORDER BY margin_N ASC, variant_id LIMIT 10"),
                     ("kx-stops", "SELECT variant_id FROM runs WHERE status <> 'complete' "
                      "ORDER BY variant_id LIMIT 200")):
        want = [r[0] for r in q(sql)]
        got = rows(tid)
        if got is None and not want and tid == "kx-stops":
            continue
        if got != want:
            fail("%s: table %s lists variants %r, the database orders them %r" % (page, tid, got, want))
    # the links to the runs' reports lead to files
    for href in drv.execute_script(
            "var o = []; document.querySelectorAll('table a[href]').forEach(function (a) {"
            " o.push(a.href); }); return o;"):
        if not href.startswith("file://") or not os.path.isfile(href[7:]):
            fail("%s: a link to %s leads nowhere" % (page, href))
    # every figure of the menu, drawn against every factor with one point a
    # variant that has it
    nkeys = q("SELECT COUNT(*) FROM factors")[0][0]
    names = drv.execute_script("return JSON.parse(document.getElementById('kx-data')"
                               ".textContent).figs.map(function (f) { return f.name; });")
    for i, name in enumerate(names):
        pts = drv.execute_script(
            "var s = document.getElementById('kx-fig'); s.value = String(arguments[0]);"
            "s.dispatchEvent(new Event('change')); var o = [];"
            "document.querySelectorAll('canvas.kxfig[data-kind=scatter]').forEach(function (c) {"
            " o.push(c.getAttribute('data-points')); }); return o;", i)
        if name in cols:
            want = q("SELECT COUNT(*) FROM summary WHERE %s IS NOT NULL" % name)[0][0]
        elif name == "peak_knee_deg":
            want = q("SELECT COUNT(DISTINCT variant_id) FROM phases WHERE knee_hi_deg IS NOT NULL")[0][0]
        else:
            want = q("SELECT COUNT(*) FROM runs WHERE %s IS NOT NULL" % name)[0][0]
        if len(pts) != nkeys or any(p != str(want) for p in pts):
            fail("%s: figure %s drew %r points on %d plots, the database has %d values on %d keys"
                 % (page, name, pts, len(pts), want, nkeys))
    drv.execute_script("var s = document.getElementById('kx-fig'); s.value = '0';"
                       "s.dispatchEvent(new Event('change'));")
    db.close()


# A screenshot is "not blank" when enough of it differs from its background
# and it has enough distinct colours.  Measured at 1280x800 (Debian 12's
# Chromium, headless): an empty page 0 % and 1 colour; a page of only its
# <h1> title 0.58 % and 32 colours; a run page's header and session tables
# as bare text (no style sheet, no figures) 4.1 % and 65 colours; kneexo's
# pages of tests/cli/report.sh 5.0-11.8 % (the patient's page the least)
# and 99-326 colours.  2 % is over three times a title-only page and 2.5
# times below the thinnest real page; 48 colours is over a title's
# anti-aliased text and half the fewest of a real page.
SHOT_MIN_NONBG = 0.02
SHOT_MIN_COLOURS = 48


def screenshot_stats(drv, png):
    """(fraction of pixels unlike the background, distinct colours): the
    PNG decoded by the browser (no PIL here) into a canvas off the page,
    the background its most frequent colour, "unlike" more than 24 in a
    channel, colours counted at 5 bits a channel."""
    import base64
    return drv.execute_async_script("""
        var done = arguments[arguments.length - 1], img = new Image();
        img.onerror = function () { done([0, 0]); };
        img.onload = function () {
          var c = document.createElement('canvas'); c.width = img.width; c.height = img.height;
          var g = c.getContext('2d'); g.drawImage(img, 0, 0);
          var d = g.getImageData(0, 0, c.width, c.height).data, n = d.length / 4;
          var hist = new Map(), best = 0, bg = 0;
          for (var i = 0; i < d.length; i += 4) {
            var k = (d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3);
            var v = (hist.get(k) || 0) + 1; hist.set(k, v);
            if (v > best) { best = v; bg = i; }
          }
          var r = d[bg], gg = d[bg + 1], b = d[bg + 2], off = 0;
          for (var i = 0; i < d.length; i += 4)
            if (Math.abs(d[i] - r) > 24 || Math.abs(d[i + 1] - gg) > 24 || Math.abs(d[i + 2] - b) > 24) off++;
          done([off / n, hist.size]);
        };
        img.src = 'data:image/png;base64,' + arguments[0];""", base64.b64encode(png).decode())


def run_checks(drv, page, runs, patient, study):
    # summary numbers as run.json has them
    docs = []
    for d in runs:
        with open(os.path.join(d, "run.json")) as f:
            docs.append(json.load(f))
    # a comparison shows the phases every run has (by index)
    shared = min(len(j.get("summary", {}).get("phases", [])) for j in docs) if docs else 0
    for r, d in enumerate(runs):
        js = docs[r]
        prefix = "" if len(runs) == 1 else "run%d." % (r + 1)
        keys = summary_numbers(js, nested=len(runs) == 1 and not patient)
        if len(runs) > 1:
            keys = [k for k in keys if not k[0].startswith("safety_stop") and
                    not any(k[0].startswith("phases[%d]." % p) for p in
                            range(shared, len(js["summary"].get("phases", []))))]
        if not keys:
            fail("%s: run.json has no summary" % d)
        texts = drv.execute_script(
            "var o = {}; document.querySelectorAll('[data-key]').forEach("
            "function (e) { o[e.getAttribute('data-key')] = e.textContent; }); return o;")
        if patient:
            keys = [k for k in keys if prefix + k[0] in texts]
            if len(keys) < 5:
                fail("%s: run %d shows %d summary numbers, expected 5" % (page, r + 1, len(keys)))
        for key, v in keys:
            t = texts.get(prefix + key)
            if t is None:
                fail("%s: no element data-key=%s" % (page, prefix + key))
                continue
            try:
                got = float(t.replace("\u2212", "-"))
            except ValueError:
                fail("%s: %s shows '%s', run.json has %r" % (page, prefix + key, t, v))
                continue
            if float("%.6g" % v) != got:
                fail("%s: %s shows %s, run.json has %r" % (page, prefix + key, t, v))
        # the drive's name and the control's modes, as run.json has them
        if len(runs) == 1 and not patient and isinstance(js.get("control"), dict):
            for i, ph in enumerate(js["control"].get("phases", [])):
                if "guidance" not in ph:
                    continue
                t = texts.get("control.phases[%d].mode" % i)
                if t != ph.get("mode"):
                    fail("%s: control.phases[%d].mode shows %r, run.json has %r"
                         % (page, i, t, ph.get("mode")))
            name = drv.execute_script(
                "var e = document.getElementById('kx-drive-name'); return e ? e.textContent : null;")
            if name != js["control"].get("device_drive"):
                fail("%s: the drive shows %r, run.json has %r" % (page, name, js["control"].get("device_drive")))
        st = texts.get(prefix + "status")
        if not patient and st != js.get("status"):
            fail("%s: status shows %r, run.json has %r" % (page, st, js.get("status")))


def check_page(drv, argv):
    """One page: argv as on the command line (without --batch)."""
    bench = "--bench" in argv
    patient = "--patient" in argv
    study = "--study" in argv
    argv = [a for a in argv if a not in ("--bench", "--patient", "--study")]
    shot = None
    if "--shot" in argv:
        i = argv.index("--shot")
        shot = argv[i + 1]
        del argv[i:i + 2]
    if not argv or (study and len(argv) != 2):
        print(__doc__, file=sys.stderr)
        return 2
    nfail = len(FAILS)
    page, runs = os.path.abspath(argv[0]), argv[1:]
    drv.get_log("browser")                    # what an earlier page left
    drv.get("file://" + page)
    deadline = time.time() + 60
    while time.time() < deadline:
        if drv.execute_script("return document.body && document.body.getAttribute('data-kx-drawn')"):
            break
        time.sleep(0.05)
    else:
        fail("%s: the page did not finish drawing (body data-kx-drawn)" % page)
    for e in drv.get_log("browser"):
        if e.get("level") == "SEVERE":
            fail("%s: console: %s" % (page, e.get("message")))
    if study:
        study_checks(drv, page, runs[0])
    else:
        run_checks(drv, page, runs, patient, study)
    # every figure drawn and not blank
    figs = drv.execute_script("""
        var out = [];
        document.querySelectorAll('canvas.kxfig').forEach(function (c) {
          var g = c.getContext('2d'), w = c.width, h = c.height, n = 0;
          if (w && h) {
            var d = g.getImageData(0, 0, w, h).data;
            for (var i = 0; i < d.length; i += 4)
              if (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200) n++;
          }
          out.push([c.getAttribute('data-kind') + ' ' + c.getAttribute('data-i'),
                    c.getAttribute('data-drawn'), n, w * h]);
        });
        return out;""")
    if not figs:
        fail("%s: no figure" % page)
    for name, drawn, n, area in figs:
        if drawn != "1":
            fail("%s: figure %s not drawn" % (page, name))
        elif n < area * 0.002:
            fail("%s: figure %s is blank (%d dark pixels)" % (page, name, n))
    # every still (a PNG data: URL) decoded to an image
    stills = "return Array.prototype.map.call(document.querySelectorAll('img.kx-still'), " \
             "function (i) { return [i.alt, i.complete, i.naturalWidth]; });"
    deadline = time.time() + 30
    while time.time() < deadline and not all(c for _, c, _ in drv.execute_script(stills)):
        time.sleep(0.05)
    for alt, comp, w in drv.execute_script(stills):
        if not comp or not w:
            fail("%s: still %s did not load" % (page, alt))
    # a screenshot that is not blank
    drv.execute_script("window.scrollTo(0, 0)")
    png = drv.get_screenshot_as_png()
    if shot:
        with open(shot, "wb") as f:
            f.write(png)
    w = int.from_bytes(png[16:20], "big")
    h = int.from_bytes(png[20:24], "big")
    if (w, h) != (1280, 800):
        fail("%s: screenshot is %dx%d, not 1280x800" % (page, w, h))
    nonbg, ncol = screenshot_stats(drv, png)
    if nonbg < SHOT_MIN_NONBG or ncol < SHOT_MIN_COLOURS:
        fail("%s: the screenshot looks blank: %.2f %% of its pixels differ from the background "
             "(at least %.1f %% wanted), %d distinct colours (at least %d)"
             % (page, 100 * nonbg, 100 * SHOT_MIN_NONBG, ncol, SHOT_MIN_COLOURS))
    print("%s: screenshot: %.2f %% non-background pixels, %d colours" % (page, 100 * nonbg, ncol))
    if bench:
        ms = drv.execute_script(
            "var m = performance.getEntriesByName('kx-load'); return m.length ? m[0].duration : null;")
        dom = drv.execute_script(
            "var n = performance.getEntriesByType('navigation')[0];"
            "return n ? n.domContentLoadedEventEnd : null;")
        print("%s: %d figures; page load to figures drawn %.0f ms (DOMContentLoaded %.0f ms)"
              % (page, len(figs), ms or float("nan"), dom or float("nan")))
    print("%s: %d figures checked, %d failures" % (page, len(figs), len(FAILS) - nfail))
    return 0


def main(argv):
    jobs = [argv]
    if argv[:1] == ["--batch"] and len(argv) == 2:
        import shlex
        with open(argv[1]) as f:
            jobs = [shlex.split(l) for l in f if l.strip() and not l.startswith("#")]
    if not jobs or not jobs[0]:
        print(__doc__, file=sys.stderr)
        return 2
    drv, prof = driver()
    try:
        drv.set_page_load_timeout(120)
        drv.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                            {"width": 1280, "height": 800, "deviceScaleFactor": 1,
                             "mobile": False})
        for j in jobs:
            if check_page(drv, j) == 2:
                return 2
    finally:
        drv.quit()
        shutil.rmtree(prof, ignore_errors=True)
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
