#!/usr/bin/env python3
"""Every document the README and the docs cite, and every repository path they name, exists.

Checked: any Markdown document named (docs/grain.md, METHOD.md), and any path that starts at a
top-level folder of the repository (data/paper/table1_kinematic_cor.csv, src/cli/cmd_collide.cpp).
A citation resolves relative to the repository root, the citing document's folder, docs/reference/
(the reference documents, cited by bare name) or src/ (headers cited as module/file.hpp). Names of
files a command writes (calibration.csv) are outputs, not citations. The reference documents
themselves are not scanned: they cite other projects' sources (LIGGGHTS, the paper's data folder).
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1]).resolve()
documents = [root / "README.md", *sorted(p for p in (root / "docs").rglob("*.md") if "reference" not in p.parts)]
token = re.compile(r"(?<![\w./-])((?:[\w.-]+/)*[\w.-]+\.(?:md|csv|toml|py|sh|cpp|hpp|txt|cmake|stl|json))(?![\w/-])")
top_level = {p.name for p in root.iterdir() if p.is_dir() and not p.name.startswith(".") and p.name != "build"}
top_level -= {"results"}


def is_citation(name):
    if name == "report.md":  # what `cordem report` writes
        return False
    if name.endswith(".md"):
        return not re.fullmatch(r"[A-Z]+\.md", name) or name in {"METHOD.md", "MAIZE.md", "README.md"}
    return name.split("/")[0] in top_level and "/" in name


missing = []
for doc in documents:
    in_fence = False
    for number, line in enumerate(doc.read_text(encoding="utf-8").splitlines(), 1):
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
        for name in token.findall(line):
            if not is_citation(name) or "*" in name:
                continue
            candidates = [root / name, doc.parent / name, root / "docs" / "reference" / name, root / "src" / name]
            if not any(c.exists() for c in candidates):
                missing.append(f"{doc.relative_to(root)}:{number}: {name}")
for m in missing:
    print(m)
print(f"{len(missing)} citations do not resolve" if missing else f"all citations in {len(documents)} documents resolve")
sys.exit(1 if missing else 0)
