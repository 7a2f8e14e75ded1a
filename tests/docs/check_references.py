#!/usr/bin/env python3
"""Every document the repository cites exists in the repository.

Checks, in the source, build and documentation files of a source tree (build trees, .git and
results folders are skipped):
  - Markdown links [text](target) in .md files: a relative target must exist, relative to the
    linking file; a #fragment into a Markdown file must match one of its headings;
  - every path docs/... : it must exist (relative to the tree's root);
  - every name ending in .md (MODEL.md, fuzz/README.md, ...): it must exist relative to the
    root or to the citing file's folder, unless it is one of the report files the commands write
    (OUTPUT_NAMES);
  - a section cited as docs/NAME.md, "Heading" (or docs/NAME.md "Heading"): NAME.md must have a
    heading that contains the quoted text.

Usage: check_references.py ROOT        exit 0 when every reference resolves, 1 listing the broken
       check_references.py --self-test  checks that the checker catches broken references
"""
import os
import re
import sys
import tempfile

SKIP_DIRS = {".git", "results", "__pycache__", "node_modules"}
SUFFIXES = (".h", ".cc", ".py", ".cmake", ".md", ".txt", ".in", ".json", ".sh")
NAMES = {"Makefile", "CMakeLists.txt", "run"}
# Markdown files the commands write into their output folders (not repository files).
OUTPUT_NAMES = {"report.md", "comparison.md"}
SELF = os.path.join("tests", "docs", "check_references.py")

MD_LINK = re.compile(r"\[[^\]\n]*\]\(([^)\s]+)\)")
DOCS_PATH = re.compile(r"(?<![\w./-])docs/[\w./-]*[\w]")
MD_NAME = re.compile(r"(?<![\w./-])((?:[\w.-]+/)*[\w.-]+\.md)(?![\w])")
SECTION = re.compile(r"(?<![\w./-])(docs/[\w./-]+\.md),? \"([^\"\n]+)\"")
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$", re.M)


def is_build_tree(path):
    return os.path.exists(os.path.join(path, "CMakeCache.txt"))


def source_files(root):
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith("build")
                         and not is_build_tree(os.path.join(folder, d)))
        for name in sorted(files):
            if name.endswith(SUFFIXES) or name in NAMES:
                yield os.path.join(folder, name)


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to dashes."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def headings(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = re.sub(r"```.*?```", "", f.read(), flags=re.S)
    return [h.replace("`", "") for h in HEADING.findall(text)]


def check(root):
    """Returns a list of 'FILE:LINE: message' for every broken reference under root."""
    root = os.path.abspath(root)
    broken = []

    def exists(rel, base):
        return os.path.exists(os.path.join(root, rel)) or os.path.exists(os.path.join(base, rel))

    for path in source_files(root):
        if os.path.relpath(path, root) == SELF:
            continue  # this checker: its examples are broken on purpose
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except UnicodeDecodeError:
            continue
        base = os.path.dirname(path)
        shown = os.path.relpath(path, root)
        for number, line in enumerate(text.splitlines(), 1):
            where = f"{shown}:{number}"
            if path.endswith(".md"):
                for target in MD_LINK.findall(line):
                    if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                        continue
                    file_part, _, fragment = target.partition("#")
                    full = os.path.normpath(os.path.join(base, file_part))
                    if not os.path.exists(full):
                        broken.append(f"{where}: link to '{target}': no such file")
                    elif fragment and full.endswith(".md"):
                        if fragment not in {slug(h) for h in headings(full)}:
                            broken.append(f"{where}: link to '{target}': no such heading")
            for ref in DOCS_PATH.findall(line):
                if not os.path.exists(os.path.join(root, ref.rstrip("."))):
                    broken.append(f"{where}: '{ref}': no such file in the repository")
            for ref in MD_NAME.findall(line):
                if ref.startswith("docs/") or os.path.basename(ref) in OUTPUT_NAMES:
                    continue  # docs/ paths are checked above
                if not exists(ref, base):
                    broken.append(f"{where}: '{ref}': no such file in the repository")
            for ref, section in SECTION.findall(line):
                full = os.path.join(root, ref)
                if os.path.exists(full) and not any(section in h for h in headings(full)):
                    broken.append(f"{where}: '{ref}' has no section \"{section}\"")
    return broken


def self_test():
    """The checker must pass a clean tree and name each kind of broken reference in a bad one."""
    def tree(files):
        root = tempfile.mkdtemp(prefix="yawlab_refs_")
        for rel, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        return root

    good = tree({"README.md": "See [the model](docs/model.md#axes-and-signs) and docs/model.md.\n",
                 "docs/model.md": "# The model\n\n## Axes and signs\n",
                 "model/a.h": '// Axes (docs/model.md, "Axes and signs"); fuzz/README.md\n',
                 "fuzz/README.md": "# fuzz\nwrites OUT/report.md\n"})
    problems = check(good)
    if problems:
        print("self-test: a clean tree was reported broken:\n  " + "\n  ".join(problems))
        return 1
    bad = tree({"README.md": "[gone](docs/missing.md) [anchor](docs/model.md#no-such)\n",
                "docs/model.md": "# The model\n",
                "model/a.h": "// see MODEL.md\n",
                "model/b.cc": '// (docs/model.md, "Tires")\n// docs/nothing.md\n'})
    problems = check(bad)
    expected = ["README.md:1: link to 'docs/missing.md'",
                "README.md:1: link to 'docs/model.md#no-such'", "model/a.h:1: 'MODEL.md'", "model/b.cc:1: 'docs/model.md' has no section",
                "model/b.cc:2: 'docs/nothing.md'"]
    missed = [e for e in expected if not any(p.startswith(e) for p in problems)]
    if missed:
        print("self-test: broken references not caught:\n  " + "\n  ".join(missed))
        print("reported:\n  " + "\n  ".join(problems))
        return 1
    print(f"self-test: a clean tree passes; {len(problems)} broken references caught")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2:
        print(__doc__)
        return 2
    problems = check(argv[1])
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} reference(s) to files or sections the repository does not have")
        return 1
    print("every cited document and section exists")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
