#!/usr/bin/env python3
"""Checks a report page as Chromium rendered it (the DOM from --dump-dom, with the
probe script of report_browser.sh run): every figure rendered with a size, every
axis has finite tick labels in a sensible range for what it shows, and every link
or image points at something that exists.

  report_page_check.py DOM_FILE PAGE_DIR [--limit L] [--min-figures N]

--limit L: the sweep has a case with |tau1| <= L; a torque figure must show it.
Exit status 1 with one line per problem."""
import argparse
import html.parser
import math
import os
import re
import sys
import urllib.parse

NUMBER = re.compile(r"^[-+\u2212]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
NOT_FINITE = re.compile(r"^[-+]?(inf|nan)", re.I)
DATE = re.compile(r"^\d{4}-\d{2}-\d{2}$")


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids, self.refs, self.figures, self.broken = set(), [], [], []
        self.stack = []        # (tag, text-anchor in force)
        self.figure = None     # the figure being read
        self.text = None       # text of the <text> element being read

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        for k in ("href", "src", "xlink:href"):
            if a.get(k) is not None and tag != "base":
                self.refs.append((tag, a[k]))
        if tag == "img" and a.get("data-broken"):
            self.broken.append(a.get("src", "?"))
        anchor = a.get("text-anchor", self.stack[-1][1] if self.stack else "start")
        if tag in ("br", "img", "meta", "link", "hr", "input"):
            return
        self.stack.append((tag, anchor))
        if tag == "figure":
            self.figure = {"attrs": a, "x": [], "y": [], "bad": [], "dates": 0}
            self.figures.append(self.figure)
        elif tag == "text" and self.figure is not None:
            self.text = ""

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in ("br", "img", "meta", "link", "hr", "input"):
            self.handle_endtag(tag)

    def handle_data(self, data):
        if self.text is not None:
            self.text += data

    def handle_endtag(self, tag):
        if not self.stack:
            return
        t, anchor = self.stack.pop()
        while t != tag and self.stack:
            t, anchor = self.stack.pop()
        if tag == "text" and self.text is not None:
            self.label(self.text.strip(), anchor)
            self.text = None
        elif tag == "figure":
            self.figure = None

    def label(self, s, anchor):
        f = self.figure
        if NOT_FINITE.match(s):
            f["bad"].append(s)
        elif DATE.match(s):
            f["dates"] += 1
        elif NUMBER.match(s):
            v = float(s.replace("\u2212", "-"))
            # gnuplot right-aligns y tick labels and centres x tick labels.
            (f["y"] if anchor == "end" else f["x"] if anchor == "middle" else []).append(v)


def check_figure(i, f, limit, problems):
    a = f["attrs"]
    name = f"figure {i + 1} ({a.get('data-y') or a.get('data-x') or 'untyped'})"
    say = lambda m: problems.append(f"{name}: {m}")
    if a.get("data-rendered") != "yes":
        say(f"not rendered by the browser ({a.get('data-rendered', 'no probe result')})")
    if f["bad"]:
        say(f"non-finite tick labels {f['bad'][:3]}")
    ys, xs = f["y"], f["x"]
    if len(set(ys)) < 2:
        say(f"fewer than two y tick labels: {ys}")
    if a.get("data-x") == "date":
        if f["dates"] < 1:
            say("a date axis without dates")
    elif len(set(xs)) < 2:
        say(f"fewer than two x tick labels: {xs}")
    for v in xs + ys:
        if not math.isfinite(v) or abs(v) >= 1e5:
            say(f"tick label {v:g} out of any sensible range")
            break
    kind = a.get("data-y")
    if kind == "angle" and ys and max(map(abs, ys)) >= 1e4:
        say(f"angle axis runs to {max(map(abs, ys)):g} rad")
    if kind == "rate" and ys and (min(ys) < -0.1 or max(ys) > 1.1):
        say(f"rate axis [{min(ys):g}, {max(ys):g}] is not within [0, 1]")
    if kind == "torque" and "data-limit" in a and ys:
        lim = float(a["data-limit"])
        if max(map(abs, ys)) > 1.5 * lim + 1e-9:
            say(f"torque axis runs to {max(map(abs, ys)):g} N m with a limit of {lim:g}")


def check_refs(page, page_dir, problems):
    for tag, ref in page.refs:
        u = urllib.parse.urlparse(ref)
        if u.scheme in ("http", "https") or ref.startswith("//"):
            problems.append(f"<{tag}> refers outside the page: {ref}")
        elif u.scheme == "data":
            continue
        elif ref.startswith("#"):
            if ref[1:] not in page.ids:
                problems.append(f"<{tag}> links to a missing anchor {ref}")
        elif u.scheme in ("", "file"):
            path = urllib.parse.unquote(u.path)
            path = path if os.path.isabs(path) else os.path.join(page_dir, path)
            if not os.path.exists(path):
                problems.append(f"<{tag}> links to a missing file {ref}")
            elif u.fragment:
                pass  # anchors inside other pages are checked when those pages are
        else:
            problems.append(f"<{tag}> has an unexpected reference {ref}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dom")
    ap.add_argument("page_dir")
    ap.add_argument("--limit", type=float)
    ap.add_argument("--min-figures", type=int, default=1)
    o = ap.parse_args()
    page = Page()
    page.feed(open(o.dom, encoding="utf-8").read())
    problems = []
    if "data-probe='done'" not in open(o.dom, encoding="utf-8").read().replace('"', "'"):
        problems.append("the probe script did not run: was the page rendered by a browser?")
    if len(page.figures) < o.min_figures:
        problems.append(f"only {len(page.figures)} figures (expected at least {o.min_figures})")
    for i, f in enumerate(page.figures):
        check_figure(i, f, o.limit, problems)
    if o.limit:
        shown = [f for f in page.figures if f["attrs"].get("data-y") == "torque"
                 and abs(float(f["attrs"].get("data-limit", "nan")) - o.limit) < 1e-9]
        if not shown:
            problems.append(f"no torque figure shows the actuator limit {o.limit:g}")
    check_refs(page, o.page_dir, problems)
    problems += [f"image did not load: {s}" for s in page.broken]
    for p in problems:
        print("report_page_check:", p)
    print(f"report_page_check: {len(page.figures)} figures, {len(page.refs)} references, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
