#!/usr/bin/env python3
"""Checks the claims of the documentation that can be checked mechanically (ctest
lint.doc_claims). Usage: tests/cli/doc_claims.py REPO_ROOT [-v]

1. paths: every repository path written in backticks in docs/*.md and README.md (an
   inline code span's word that starts with a top-level folder of the repository, or
   that holds a '/' and ends in an extension; in fenced code blocks only the words
   that start with a top-level folder) exists. Globs (`tests/test_*.cpp`) must match a
   file; braces (`case{1,2,3}.toml`) are expanded; placeholders in capitals (`caseN`,
   `DIR/roa.json`) stand for any name and must match one. A relative path such as
   `effort/case1.json` must exist from the root, from the document's folder, or as the
   end of a repository path. Build and run outputs (build/, results/, /tmp) are skipped.
2. identifiers: where a document places identifiers in a repository file, "`file`
   (`name`, `Type::member`)", "`name` (`file`)" or "`Type::name` in `file`", each
   identifier occurs in that file.
3. interface: the `command(...)` declaration in docs/controllers.md's interface block
   is the one in lib/swingup/control/controller.hpp's comment (types and names), every
   registered controller declares `command` with those parameter types, and the
   registry's dispatch (registry.hpp) passes that many arguments.
4. registry: every controller in `Controllers` (lib/swingup/control/registry.hpp, which
   registry.cpp iterates) has a row in docs/controllers.md's table under its name, and
   that row names the header that defines it; every row names a registered controller;
   the `using Controllers = ...;` line that docs/controllers.md quotes is the registry's.
5. OpenMP: docs/architecture.md's rule on parallel regions (the bullet of 'Rules the
   code keeps' that names `parallel_for`) names every file of lib/, montecarlo/, app/,
   reports/, bench/ that calls parallel_for before the words "own regions", and every
   file that opens its own `#pragma omp parallel` region (all but lib/swingup/numerics/parallel.hpp,
   which is parallel_for) after them.
6. citations: no comment or document cites an issue ("issue 12", "the issue's", "#12")
   or a file outside the repository (the folder beside the clone that holds the paper's
   notes, or the notes file itself): comments cite
   the paper's equations and docs/ sections. WAIVERS lists the known exceptions in
   files this check's author could not edit; a waiver that no longer matches fails.
7. sections: a citation "docs/x.md, 'Title'" in a comment or a document names a heading
   of docs/x.md, and a link "(x.md#anchor)" in docs/*.md and README.md one of its anchors.
8. perturbation groups: every function or struct of montecarlo/ that lists two or more
   of the groups of the APP's table, app_groups() (as names or as spread fields), is
   named in docs/architecture.md's recipe for adding a group.

Prints each check and each failure as FILE:LINE: message; exit status 1 on any failure.
"""
import bisect
import glob
import itertools
import os
import re
import sys

TOP = ("lib/", "app/", "montecarlo/", "reports/", "configs/", "scripts/", "tests/", "bench/", "docs/", "fuzz/", ".ci/")
OUTPUTS = ("build/", "build-", "results/", "/", "~", "tmp/", "...")
EXT = re.compile(r"\.[A-Za-z][A-Za-z0-9]*$")
SPAN = re.compile(r"`([^`\n]+)`")
OUTPUT_DIR = re.compile(r"^[A-Z][A-Z0-9_]*/")  # DIR/roa.json, DATE/bench.json: a run's output folder
IDENT = re.compile(r"^[A-Za-z_]\w*(::[A-Za-z_]\w*)*(\(\))?$")

# Known exceptions in files outside the reach of the change that added this check,
# {(check, file, text on the line): why}. Fix the file, then delete the waiver: a waiver
# that matches nothing is itself a failure.
WAIVERS = {}
USED = set()


def waived(check, rel, line):
    """The waiver's reason if (check, rel) has a waiver whose text is on `line`."""
    for k, why in WAIVERS.items():
        if k[0] == check and k[1] == rel and k[2] in line:
            USED.add(k)
            return why
    return None


def check_waivers(rep):
    for k in WAIVERS:
        if k not in USED:
            rep.fail(k[1], 1, f"the {k[0]} waiver for {k[2]!r} matches nothing: delete it from WAIVERS in "
                              f"tests/cli/doc_claims.py")


class Report:
    def __init__(self, verbose):
        self.failures, self.verbose = [], verbose

    def fail(self, where, line, msg):
        self.failures.append(f"{where}:{line}: {msg}")

    def note(self, msg):
        if self.verbose:
            print("  " + msg)


def read(root, rel):
    with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
        return f.read()


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def doc_files(root):
    return sorted(os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "docs", "*.md"))) + ["README.md"]


# ---------------------------------------------------------------- 1. paths
def expand_braces(p):
    m = re.search(r"\{([^{}]*,[^{}]*)\}", p)
    if not m:
        return [p]
    return list(itertools.chain.from_iterable(expand_braces(p[:m.start()] + alt + p[m.end():])
                                              for alt in m.group(1).split(",")))


def placeholder_glob(p):
    """caseN.toml -> case*.toml, DIR/roa.json -> */roa.json; None if nothing to replace."""
    segs = []
    for s in p.split("/"):
        stem, ext = (s.rsplit(".", 1) + [""])[:2] if "." in s else (s, "")
        if re.fullmatch(r"[A-Z][A-Z0-9_-]*", stem):
            stem = "*"
        else:
            stem = re.sub(r"(?<=[a-z0-9_-])[A-Z]+$", "*", stem)
        segs.append(stem + ("." + ext if ext else ""))
    g = "/".join(segs)
    return g if g != p else None


def all_repo_files(root):
    out = []
    for d, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if not x.startswith(".") and not x.startswith("build")]
        out += [os.path.relpath(os.path.join(d, f), root) for f in files]
    return out


def path_exists(root, doc_dir, p, repo_files):
    """'literal', 'glob', 'placeholder', 'suffix' or None."""
    is_dir = p.endswith("/")
    for cand in expand_braces(p):
        ok = False
        for base in (root, os.path.join(root, doc_dir)):
            full = os.path.join(base, cand)
            if any(ch in cand for ch in "*?["):
                if glob.glob(full):
                    ok = "glob"
            elif os.path.isdir(full) if is_dir else os.path.exists(full):
                ok = "literal"
            if ok:
                break
        if not ok:
            g = placeholder_glob(cand.rstrip("/"))
            if g and any(glob.glob(os.path.join(b, g)) for b in (root, os.path.join(root, doc_dir))):
                ok = "placeholder"
        if not ok and not cand.startswith(TOP) and "/" in cand:
            if any(f.endswith("/" + cand.rstrip("/")) or ("/" + cand) in ("/" + os.path.dirname(f) + "/")
                   for f in repo_files):
                ok = "suffix"
        if not ok:
            return None
    return ok


def words_of_span(span):
    for w in re.split(r"[\s=,]+", span):
        w = w.strip("()[]\"'<>").rstrip(".,;:")
        if w:
            yield w


def check_paths(root, rep):
    repo_files = all_repo_files(root)
    n = skipped = 0
    for doc in doc_files(root):
        text = read(root, doc)
        fenced = False
        for i, line in enumerate(text.splitlines(), 1):
            if line.lstrip().startswith("```"):
                fenced = not fenced
                continue
            spans = [line] if fenced else [m.group(1) for m in SPAN.finditer(line)]
            for span in spans:
                for w in words_of_span(span):
                    rooted = w.startswith(TOP)
                    if fenced and not rooted:
                        continue
                    if not rooted and not ("/" in w and EXT.search(w)):
                        continue
                    if w.startswith(OUTPUTS) or "$" in w or w.startswith("-") or OUTPUT_DIR.match(w):
                        skipped += 1
                        rep.note(f"skip (output or variable) {doc}:{i}: {w}")
                        continue
                    n += 1
                    how = path_exists(root, os.path.dirname(doc), w, repo_files)
                    if how is None:
                        rep.fail(doc, i, f"path `{w}` does not exist in the repository")
                    elif how != "literal":
                        rep.note(f"{how}: {doc}:{i}: {w}")
    print(f"paths: {n} repository paths in backticks in docs/*.md and README.md ({skipped} outputs skipped)")


# ---------------------------------------------------------------- 2. identifiers
def check_identifiers(root, rep):
    """"`path` (`a`, `B::c`)", "`a` (`path`)" and "`a` in `path`": a occurs in path."""
    top = "|".join(re.escape(t) for t in TOP)
    path = r"`((?:%s)[^`\s]+\.\w+)`" % top
    forms = (re.compile(path + r"\s*\((`[^()]*)\)"),                       # path (`idents`)
             re.compile(r"(`[^`\n]+`)\s*\(" + path + r"[^()]*\)"),          # ident (path)
             re.compile(r"(`[^`\n]+`)\s+in\s+" + path))                      # ident in path
    n = 0
    for doc in doc_files(root):
        text = read(root, doc)
        for k, pat in enumerate(forms):
            for m in pat.finditer(text):
                rel, idents, at = (m.group(1), m.group(2), m.start(2)) if k == 0 else (m.group(2), m.group(1), m.start(1))
                if not os.path.isfile(os.path.join(root, rel)):
                    continue  # reported by the path check
                code = read(root, rel)
                for s in SPAN.finditer(idents):
                    ident = s.group(1)
                    if not IDENT.match(ident) or (k > 0 and not re.search(r"[_:A-Z]", ident)):
                        continue  # "`word` (`path`)", "`word` in `path`": prose unless code-like
                    n += 1
                    rep.note(f"identifier {doc}:{line_of(text, at + s.start())}: {ident} in {rel}")
                    for part in ident.rstrip("()").split("::"):
                        if not re.search(r"\b%s\b" % re.escape(part), code):
                            rep.fail(doc, line_of(text, at + s.start()), f"`{ident}`: `{part}` does not occur in {rel}")
    print(f"identifiers: {n} identifiers that docs place in a named file occur in it")


# ---------------------------------------------------------------- 3. interface
def split_params(s):
    out, depth, cur = [], 0, ""
    for ch in s:
        if ch in "<(":
            depth += 1
        elif ch in ">)":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur)
    return out


def param(p):
    """(type, name or None) of one C++ parameter."""
    p = re.sub(r"/\*.*?\*/", " ", p).split("=")[0]
    toks = re.findall(r"[A-Za-z_]\w*|::|[&*<>]", p)
    if len(toks) > 1 and re.match(r"[A-Za-z_]", toks[-1]) and toks[-2] != "::" and toks[-1] not in ("const",):
        return " ".join(toks[:-1]), toks[-1]
    return " ".join(toks), None


COMMAND = re.compile(r"Command\s+command\s*\(([^()]*)\)\s*const")


def struct_body(text, name):
    m = re.search(r"\bstruct\s+%s\b([^;{]*)\{" % re.escape(name), text)
    if not m:
        return None, None
    depth, i = 0, m.end() - 1
    for j in range(i, len(text)):
        depth += {"{": 1, "}": -1}.get(text[j], 0)
        if depth == 0:
            return text[i:j], m.group(1)
    return text[i:], m.group(1)


def find_struct(root, name):
    for path in sorted(glob.glob(os.path.join(root, "lib", "swingup", "control", "*.hpp"))):
        text = read(root, os.path.relpath(path, root))
        body, bases = struct_body(text, name)
        if body is not None:
            return os.path.relpath(path, root), body, bases
    return None, None, None


def command_of(root, name, seen=()):
    """(file, params text) of the command() a registered type declares or inherits."""
    rel, body, bases = find_struct(root, name)
    if body is None:
        return None, None
    m = COMMAND.search(body)
    if m:
        return rel, m.group(1)
    for base in re.findall(r"([A-Za-z_]\w*)\s*(?:<[^{]*)?", bases or ""):
        if base not in ("public", "private", "protected") and base not in seen:
            f, p = command_of(root, base, seen + (name,))
            if p is not None:
                return f, p
    return rel, None


def registered(root, rep):
    """[(type, name, header)] from registry.hpp's Controllers, in order."""
    text = read(root, "lib/swingup/control/registry.hpp")
    m = re.search(r"using\s+Controllers\s*=\s*ControllerList<([^;]*)>\s*;", text)
    if not m:
        rep.fail("lib/swingup/control/registry.hpp", 1, "no `using Controllers = ControllerList<...>;`")
        return [], None
    out = []
    for t in (x.strip() for x in m.group(1).split(",")):
        rel, body, _ = find_struct(root, t)
        nm = re.search(r'static\s+constexpr\s+const\s+char\s*\*\s*name\s*=\s*"([^"]+)"', body or "")
        if not nm:
            rep.fail("lib/swingup/control/registry.hpp", line_of(text, m.start()),
                     f"registered type {t}: no struct with a `name` in lib/swingup/control/*.hpp")
            continue
        out.append((t, nm.group(1), rel))
    return out, " ".join(m.group(0).split())


def check_interface(root, rep, controllers):
    doc, hdr = "docs/controllers.md", "lib/swingup/control/controller.hpp"
    dtext, htext = read(root, doc), read(root, hdr)
    dm = [m for m in COMMAND.finditer(dtext)]
    hm = [m for m in re.finditer(r"//.*?(Command\s+command\s*\(([^()]*)\)\s*const)", htext)]
    if not dm:
        rep.fail(doc, 1, "no `Command command(...) const` in the interface")
        return
    if not hm:
        rep.fail(hdr, 1, "no `Command command(...) const` in the interface comment")
        return
    want = [param(p) for p in split_params(hm[0].group(2))]
    for m in dm:
        got = [param(p) for p in split_params(m.group(1))]
        if got != want and not (got[1:] == want and got[0][0] == "Data &"):  # the per-run data form
            rep.fail(doc, line_of(dtext, m.start()),
                     f"`command({m.group(1).strip()})` is not the interface's `command({hm[0].group(2).strip()})` ({hdr})")
    types = [t for t, _ in want]
    for t, name, _ in controllers:
        rel, params = command_of(root, t)
        if params is None:
            rep.fail(rel or "lib/swingup/control", 1, f"{t} ({name}) declares no `Command command(...) const`")
            continue
        got = [ty for ty, _ in (param(p) for p in split_params(params))]
        # A law with per-run data takes it first (controller.hpp's second form).
        if got != types and got != ["Data &"] + types:
            rep.fail(rel, line_of(read(root, rel), read(root, rel).find(params)),
                     f"{t}::command takes ({', '.join(got)}), the interface ({', '.join(types)}), or (Data &, ...) with per-run data")
    rtext = read(root, "lib/swingup/control/registry.hpp")
    call = re.search(r"k\.command\(([^()]*)\)", rtext)
    if not call or len(split_params(call.group(1))) != len(want):
        rep.fail("lib/swingup/control/registry.hpp", line_of(rtext, call.start()) if call else 1,
                 f"the dispatch does not pass the interface's {len(want)} arguments")
    names = [n for _, n in want if n]
    for n in names:
        if not re.search(r"`%s`" % re.escape(n), COMMAND.sub("", dtext)):
            rep.fail(doc, line_of(dtext, dm[0].start()), f"the parameter `{n}` of command() is not described in the text")
    print(f"interface: command({', '.join(f'{t} {n}' if n else t for t, n in want)}) in {doc} = {hdr}; "
          f"{len(controllers)} controllers declare it; the registry passes {len(want)} arguments")


# ---------------------------------------------------------------- 4. registry
def check_registry(root, rep, controllers, using_line):
    doc = "docs/controllers.md"
    text = read(root, doc)
    rows = {}
    for i, line in enumerate(text.splitlines(), 1):
        m = re.match(r"\|\s*`([a-z_0-9-]+)`\s*\|", line)
        if m:
            rows[m.group(1)] = (i, line)
    for t, name, header in controllers:
        if name not in rows:
            rep.fail(doc, 1, f"the registered controller `{name}` ({t}) has no row in the controllers table")
        elif f"`{header}`" not in rows[name][1]:
            rep.fail(doc, rows[name][0], f"the row of `{name}` does not name its header `{header}`")
    names = {n for _, n, _ in controllers}
    for name, (i, _) in rows.items():
        if name not in names:
            rep.fail(doc, i, f"the table names `{name}`, which is not a registered controller")
    quoted = [m for m in re.finditer(r"using\s+Controllers\s*=[^;]*;", text)]
    if using_line and not quoted:
        rep.fail(doc, 1, "does not quote the registry's `using Controllers = ...;`")
    for m in quoted:
        if " ".join(m.group(0).split()) != using_line:
            rep.fail(doc, line_of(text, m.start()), f"quotes `{' '.join(m.group(0).split())}`, the registry has `{using_line}`")
    print(f"registry: {len(controllers)} registered controllers ({', '.join(n for _, n, _ in controllers)}) "
          f"each have their row and header in {doc}")


# ---------------------------------------------------------------- 5. OpenMP
def rule_on_parallel_regions(text):
    """The bullet of 'Rules the code keeps' that names `parallel_for`: (its text, its line)."""
    sec = re.search(r"^## Rules the code keeps\n(.*?)(?=^## |\Z)", text, re.M | re.S)
    if not sec:
        return None, 1
    for b in re.finditer(r"^- .*?(?=^- |^\s*$|\Z)", sec.group(1), re.M | re.S):
        if "`parallel_for`" in b.group(0):
            return b.group(0), line_of(text, sec.start(1) + b.start())
    return None, line_of(text, sec.start())


def check_openmp(root, rep):
    """The rule names every file that calls parallel_for before the words "own regions",
    and every file that opens its own region after them."""
    doc = "docs/architecture.md"
    text, line = rule_on_parallel_regions(read(root, doc))
    if text is None:
        rep.fail(doc, line, "no rule on parallel regions (a bullet naming `parallel_for`) in 'Rules the code keeps'")
        return
    text = " ".join(text.split())
    cut = text.find("own regions")
    loops, regions = (text, "") if cut < 0 else (text[:cut], text[cut:])
    named = lambda rel, part: f"`{rel}`" in part or f"`{os.path.basename(rel)}`" in part
    own, users = [], []
    for d in ("lib", "montecarlo", "app", "reports", "bench"):
        for path in sorted(glob.glob(os.path.join(root, d, "**", "*.[ch]pp"), recursive=True)):
            rel = os.path.relpath(path, root)
            if rel == "lib/swingup/numerics/parallel.hpp":
                continue
            src = read(root, rel)
            for pattern, found, part, what in (
                    (r"#\s*pragma\s+omp\s+parallel", own, regions, "opens its own OpenMP region, but the rule on "
                     "parallel regions ({}) does not name it after 'own regions'"),
                    (r"\bparallel_for\s*\(", users, loops, "calls parallel_for, but the rule on parallel regions ({}) "
                     "does not name it among its loops")):
                m = re.search(pattern, src)
                if m:
                    found.append(rel)
                    if not named(rel, part):
                        rep.fail(rel, line_of(src, m.start()), what.format(f"{doc}:{line}"))
    print(f"openmp: the rule at {doc}:{line} names the {len(users)} files that call parallel_for and the "
          f"{len(own)} that open their own regions ({', '.join(own) or 'none'})")


# ---------------------------------------------------------------- 6. citations
CITATION = re.compile(r"\b[Ii]ssues?\b|(?:^|(?<=[\s(\[]))#\d{1,5}\b|\.\./" + r"shared\b|notes-" + r"on-the-paper|"
                      r"github\.com/\S+/(?:issues|pull)/")
SCAN = ("lib", "app", "montecarlo", "reports", "bench", "tests", "scripts", "docs", "configs", "fuzz", ".ci")
NOT_SCANNED = ("tests/data/", "fuzz/corpus/")
ME = "tests/cli/doc_claims.py"  # this file names the patterns it looks for


def check_citations(root, rep):
    files = ["README.md", "CMakeLists.txt"]
    for d in SCAN:
        for dp, dirs, fs in os.walk(os.path.join(root, d)):
            files += [os.path.relpath(os.path.join(dp, f), root) for f in fs]
    n = 0
    for rel in sorted(set(files)):
        if rel == ME or rel.startswith(NOT_SCANNED) or not os.path.isfile(os.path.join(root, rel)):
            continue
        try:
            with open(os.path.join(root, rel), encoding="utf-8") as f:
                lines = f.read().splitlines()
        except UnicodeDecodeError:
            continue
        n += 1
        for i, line in enumerate(lines, 1):
            for m in CITATION.finditer(line):
                why = waived("citations", rel, line)
                if why:
                    print(f"  waived {rel}:{i}: {line.strip()} ({why})")
                    continue
                rep.fail(rel, i, f"cites {m.group(0)!r}: cite the paper's equations or a docs/ section, "
                                 f"never an issue or a file outside the repository")
    print(f"citations: {n} text files scanned for issue numbers and citations of files outside the repository")


# ---------------------------------------------------------------- 7. sections
def slug(title):
    t = title.strip().lower().replace("`", "")
    t = re.sub(r"[^\w\- ]", "", t)
    return t.replace(" ", "-")


def headings(root, doc):
    """{title (lower case, no backticks): line}, {GitHub anchor: line} of a document."""
    titles, anchors, fenced = {}, {}, False
    for i, line in enumerate(read(root, doc).splitlines(), 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        m = None if fenced else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            titles.setdefault(m.group(1).replace("`", "").lower(), i)
            a, k = slug(m.group(1)), 1
            while a in anchors:
                a = f"{slug(m.group(1))}-{k}"
                k += 1
            anchors[a] = i
    return titles, anchors


def joined_lines(text):
    """The text with each line's comment leader (//, ///, #, *) dropped and the lines
    joined by spaces, so that a citation wrapped over two comment lines reads as one;
    and the offset at which each line starts."""
    out, starts, pos = [], [], 0
    for line in text.splitlines():
        line = re.sub(r"^\s*(?:///?|#+|\*)?\s?", "", line)
        starts.append(pos)
        out.append(line)
        pos += len(line) + 1
    return " ".join(out), starts


def cites_heading(title, titles):
    t = re.sub(r"\s+", " ", title).replace("`", "").lower()
    return t in titles or any(h.startswith(t + ":") for h in titles)


def check_sections(root, rep):
    """"docs/x.md, 'Title'" in comments and docs names a heading of x.md; a link
    "(x.md#anchor)" in docs and README.md names one of its anchors."""
    cache, n = {}, 0

    def of(doc):
        if doc not in cache:
            cache[doc] = headings(root, doc) if os.path.isfile(os.path.join(root, doc)) else None
        return cache[doc]

    cite = re.compile(r"(?:docs/)?([a-z][a-z_-]*\.md),\s+'((?:[^']|'s\b)+)'")
    files = ["README.md"]
    for d in SCAN:
        for dp, _, fs in os.walk(os.path.join(root, d)):
            files += [os.path.relpath(os.path.join(dp, f), root) for f in fs]
    for rel in sorted(set(files)):
        if rel == ME or rel.startswith(NOT_SCANNED) or not rel.endswith(
                (".md", ".hpp", ".cpp", ".h", ".py", ".sh", ".toml", ".txt", ".cmake")):
            continue
        joined, starts = joined_lines(read(root, rel))
        for m in cite.finditer(joined):
            doc = "README.md" if m.group(1) == "README.md" else "docs/" + m.group(1)
            h = of(doc)
            n += 1
            line = bisect.bisect_right(starts, m.start())
            if h is None:
                rep.fail(rel, line, f"cites {doc}, which does not exist")
            elif not cites_heading(m.group(2), h[0]):
                why = waived("sections", rel, m.group(0))
                if why:
                    print(f"  waived {rel}:{line}: {m.group(0)} ({why})")
                    continue
                rep.fail(rel, line, f"cites {doc}, '{m.group(2)}': no heading has that title (or that title before a ':')")
    link = re.compile(r"\]\(([A-Za-z0-9_./-]*?)#([^)\s]+)\)")
    for doc in doc_files(root):
        text = read(root, doc)
        for m in link.finditer(text):
            target = os.path.normpath(os.path.join(os.path.dirname(doc), m.group(1))) if m.group(1) else doc
            if not target.endswith(".md"):
                continue
            h = of(target)
            n += 1
            if h is None:
                rep.fail(doc, line_of(text, m.start()), f"links {target}, which does not exist")
            elif m.group(2) not in h[1]:
                rep.fail(doc, line_of(text, m.start()), f"links {target}#{m.group(2)}: no such heading")
    print(f"sections: {n} citations of docs sections ('doc.md, \'Title\'' and doc.md#anchor) name a heading")


# ---------------------------------------------------------------- 8. perturbation groups
KEYWORDS = {"if", "for", "while", "switch", "catch", "return", "else", "do", "sizeof"}
HEADER = re.compile(r"^\s*(?:template\s*<[^>]*>\s*)?(?:(?:struct|class)\s+(\w+)[^;{]*\{|"
                    r"(?:[\w:<>,*&]+\s+)+[*&]?(\w+)\s*\([^;{]*\)\s*(?:const\s*)?(?:noexcept\s*)?\{)")


def blocks(text):
    """[(qualified name, kind, first line, body text)] of the functions and structs of a
    C++ file, by brace depth (a header on one line, as this code base writes them)."""
    out, stack, depth = [], [], 0
    for i, raw in enumerate(text.splitlines(), 1):
        line = re.sub(r'"(\\.|[^"\\])*"', '""', raw).split("//")[0]
        m = HEADER.match(line)
        if m and (m.group(2) or "") not in KEYWORDS:
            struct = m.group(1) is not None
            outer = [b for b in stack if b[1] == "struct"]
            name = (outer[-1][0] + "::" if outer else "") + (m.group(1) or m.group(2))
            stack.append([name, "struct" if struct else "function", i, depth, []])
        for b in stack:
            b[4].append(raw)
        depth += line.count("{") - line.count("}")
        while stack and depth <= stack[-1][3]:
            b = stack.pop()
            out.append((b[0], b[1], b[2], "\n".join(b[4])))
    return out


def sees_groups(root, rel, seen=None):
    """True when montecarlo file `rel` includes perturbation_groups.hpp, directly or
    through the other headers of montecarlo/."""
    seen = set() if seen is None else seen
    if rel in seen:
        return False
    seen.add(rel)
    if rel.endswith("perturbation_groups.hpp"):
        return True
    for inc in re.findall(r'^#include "([^"/]+)"', read(root, rel), re.M):
        sub = os.path.join("montecarlo", inc)
        if os.path.exists(os.path.join(root, sub)) and sees_groups(root, sub, seen):
            return True
    return False


def check_perturbation_groups(root, rep):
    """Every function or struct of montecarlo/ that lists two or more perturbation groups
    (by name or by PerturbationSpread field) is named in docs/architecture.md's recipe."""
    doc = "docs/architecture.md"
    text = read(root, doc)
    b = re.search(r"^- A perturbation group of the sweeps.*?(?=^- |\Z)", text, re.M | re.S)
    if not b:
        rep.fail(doc, 1, "no recipe for a perturbation group ('- A perturbation group of the sweeps')")
        return
    recipe, line = b.group(0), line_of(text, b.start())
    # The groups are the rows of the APP's table, app_groups() in trial.cpp: {"name", &S::field, ...}.
    src = read(root, "montecarlo/trial.cpp")
    groups = re.findall(r'\{"(\w+)", &S::\w+', src)
    if len(groups) < 2:
        rep.fail("montecarlo/trial.cpp", 1, "cannot read the groups of app_groups()")
        return
    hit = re.compile(r'"(%s)"|\.(%s)\b|\b(%s)\s*=\s*0\b' % (("|".join(groups),) * 3))
    places = []
    for path in sorted(glob.glob(os.path.join(root, "montecarlo", "*.[ch]pp"))):
        rel = os.path.relpath(path, root)
        if not sees_groups(root, rel):  # a file that cannot see the groups' table lists none of them
            continue
        for name, kind, first, body in blocks(read(root, rel)):
            inner = [x for x in blocks(body)[:-1]] if kind == "struct" else []
            if inner:  # a struct's members are counted on their own
                continue
            found = {next(g for g in h.groups() if g) for h in hit.finditer(body)}
            if len(found) < 2:
                continue
            places.append(f"{rel}:{name}")
            short = name.split("::")[-1]
            if not (f"`{name}`" in recipe or re.search(r"`(\w+::)?%s(\(\))?`" % re.escape(short), recipe)):
                rep.fail(rel, first, f"{kind} {name} lists {len(found)} perturbation groups, but the recipe "
                                     f"({doc}:{line}) does not name it")
    print(f"perturbation groups: the recipe at {doc}:{line} names the {len(places)} places that list the "
          f"{len(groups)} groups ({', '.join(p.split(':', 1)[1] for p in places)})")


def main():
    args = [a for a in sys.argv[1:] if a != "-v"]
    if len(args) != 1:
        print(__doc__)
        return 2
    root = args[0]
    rep = Report("-v" in sys.argv[1:])
    check_paths(root, rep)
    check_identifiers(root, rep)
    controllers, using_line = registered(root, rep)
    check_interface(root, rep, controllers)
    check_registry(root, rep, controllers, using_line)
    check_openmp(root, rep)
    check_citations(root, rep)
    check_sections(root, rep)
    check_perturbation_groups(root, rep)
    check_waivers(rep)
    for f in rep.failures:
        print("FAIL " + f)
    print(f"doc_claims: {len(rep.failures)} failure(s)")
    return 1 if rep.failures else 0


if __name__ == "__main__":
    sys.exit(main())
