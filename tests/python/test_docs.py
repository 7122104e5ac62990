#!/usr/bin/python3
"""The project documents itself, and the documents cannot silently fall behind.

1. Every key (a name under any "properties" of the schema) and every word
   (an "enum" or "const" string) of schemas/model.schema.json is named in
   docs/model-format.md, and those of schemas/sweep.schema.json in
   docs/sweep-format.md, as `name` or `"name"` in backticks. The schemas are
   read when the test runs, so a key added to a schema fails here until the
   page names it.
2. Every complete example on those pages (a ```json block whose "schema" is
   the format's) validates against its schema, and every model example also
   passes `$OPENKRASH_BINARY check` (exit 0).
3. README.md links every page of docs/ (docs/*.md).
4. No source, script, schema, test or document cites the specification by
   its section marks ("SPEC §..."): comments cite the project's own docs.

Plain script, no pytest: run with /usr/bin/python3 (Debian's
python3-jsonschema). Prints "N passed, M failed"; exits 1 if any failed.
"""
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile

import jsonschema

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from tally import ROOT, Tally  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts"))
from jsonc import strip_comments  # noqa: E402

FORMATS = [
    # (schema file, its "schema" word, the page that documents it)
    ("schemas/model.schema.json", "openkrash.model/1", "docs/model-format.md"),
    ("schemas/sweep.schema.json", "openkrash.sweep/1", "docs/sweep-format.md"),
]


def schema_words(node, keys, words):
    """Collects property names and enum/const strings anywhere in a schema."""
    if isinstance(node, dict):
        for k, v in node.items():
            if k == "properties" and isinstance(v, dict):
                keys.update(v.keys())
            elif k == "enum" and isinstance(v, list):
                words.update(x for x in v if isinstance(x, str))
            elif k == "const" and isinstance(v, str):
                words.add(v)
            schema_words(v, keys, words)
    elif isinstance(node, list):
        for v in node:
            schema_words(v, keys, words)


def named(text, name):
    return f"`{name}`" in text or f'`"{name}"`' in text


def json_blocks(text):
    return re.findall(r"^```json\n(.*?)^```", text, flags=re.S | re.M)


def find_binary():
    env = os.environ.get("OPENKRASH_BINARY")
    if env:
        return env
    p = ROOT / "build" / "openkrash"
    return str(p) if p.exists() else None


def source_files():
    """Tracked text files of the project (git), else a walk of the tree."""
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True,
                             text=True, check=True).stdout.split("\n")
        files = [ROOT / f for f in out if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for dirpath, dirnames, filenames in os.walk(ROOT):
            dirnames[:] = [d for d in dirnames if not d.startswith(("build", ".git", "results"))]
            files += [pathlib.Path(dirpath) / f for f in filenames]
    exts = {".cc", ".h", ".in", ".py", ".sh", ".txt", ".json", ".md", ".js", ".html",
            ".css", ".cmake"}
    return [f for f in files
            if f.is_file() and (f.suffix in exts or f.name in ("run", "CMakeLists.txt"))
            and "vendor" not in f.parts]


def main():
    t = Tally()
    binary = find_binary()
    if binary is None:
        print("note: OPENKRASH_BINARY not set and no build/openkrash: examples not run")

    # 1 and 2: schemas against their pages, examples against both.
    for schema_file, word, page_file in FORMATS:
        schema = json.loads((ROOT / schema_file).read_text())
        page = (ROOT / page_file).read_text()
        keys, words = set(), set()
        schema_words(schema, keys, words)
        t.check(len(keys) > 20, f"{schema_file}: keys found", f"only {sorted(keys)}")
        for k in sorted(keys):
            t.check(named(page, k), f"{page_file} names the key `{k}` of {schema_file}")
        for w in sorted(words):
            t.check(named(page, w), f"{page_file} names the word `{w}` of {schema_file}")

        validator = jsonschema.Draft202012Validator(schema)
        examples = 0
        for k, block in enumerate(json_blocks(page)):
            try:
                doc = json.loads(strip_comments(block))
            except ValueError:
                continue  # a fragment, not a file
            if not isinstance(doc, dict) or doc.get("schema") != word:
                continue
            examples += 1
            what = f"{page_file} example {k + 1} ({doc.get('name', '')})"
            errs = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
            t.check(not errs, f"{what} validates against {schema_file}",
                    "; ".join(f"/{'/'.join(map(str, e.absolute_path))}: {e.message[:200]}"
                              for e in errs[:3]))
            if binary and word == "openkrash.model/1":
                with tempfile.TemporaryDirectory(prefix="openkrash-docs-") as tmp:
                    path = pathlib.Path(tmp) / "example.json"
                    path.write_text(block)
                    p = subprocess.run([binary, "check", str(path)], capture_output=True,
                                       text=True, timeout=60)
                    t.check(p.returncode == 0, f"openkrash check accepts {what}",
                            f"exit {p.returncode}: {(p.stdout + p.stderr).strip()[:600]}")
        t.check(examples >= 2, f"{page_file} has complete examples", f"found {examples}")

    # 3: README links every page.
    readme = (ROOT / "README.md").read_text()
    for page in sorted((ROOT / "docs").glob("*.md")):
        rel = f"docs/{page.name}"
        t.check(f"({rel})" in readme or f"`{rel}`" in readme,
                f"README.md links {rel}")

    # 4: no citation of the specification's sections.
    mark = re.compile(r"\bSPEC\b")
    me = pathlib.Path(__file__).resolve()
    for f in source_files():
        if f.resolve() == me:
            continue
        try:
            lines = f.read_text(encoding="utf-8").split("\n")
        except (UnicodeDecodeError, OSError):
            continue
        for n, line in enumerate(lines, 1):
            if mark.search(line):
                t.check(False, f"{f.relative_to(ROOT)}:{n} cites the specification, not a project doc",
                        line.strip()[:200])
    t.check(True, "the specification scan ran")

    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
