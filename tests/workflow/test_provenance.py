"""Provenance: the sources a stage's code hash covers follow its imports."""
from rpr3alg.workflow.provenance import source_hash, stage_sources


def test_stage_sources_follow_imports():
    assert "core/balls.py" in stage_sources("steps.roots")
    assert "steps/derive.py" not in stage_sources("steps.roots")
    assert source_hash("steps.roots") != source_hash("steps.factor")


def _parsed_imports(module: str) -> frozenset[str]:
    """The package modules ``module`` imports, by Python's own parser (the reference for the
    patterns provenance reads them with)."""
    import ast

    from rpr3alg.workflow.provenance import PACKAGE_DIR, _file, _name
    path = _file(module.split(".")) if module != "__init__" else PACKAGE_DIR / "__init__.py"
    here = module.split(".")[:-1] if path.name != "__init__.py" else module.split(".")
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        targets = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[:len(here) - node.level + 1] if node.level > 1 else list(here)
            elif node.module and node.module.startswith("rpr3alg"):
                base = []
            else:
                continue
            mod = node.module.split(".") if node.module else []
            mod = mod[1:] if node.level == 0 else mod
            targets = [base + mod] + [base + mod + [a.name] for a in node.names]
        elif isinstance(node, ast.Import):
            targets = [a.name.split(".")[1:] for a in node.names if a.name.startswith("rpr3alg.")]
        for t in targets:
            for k in range(1, len(t) + 1):
                f = _file(t[:k])
                if f is not None:
                    found.add(f)
    return frozenset(_name(f) for f in found) - {module}


def test_the_import_patterns_find_what_the_parser_finds_in_every_module():
    from rpr3alg.workflow.provenance import PACKAGE_DIR, _imports, _name
    modules = [_name(p) for p in sorted(PACKAGE_DIR.rglob("*.py")) if "__pycache__" not in p.parts]
    assert len(modules) > 40
    for m in modules:
        assert _imports(m) == _parsed_imports(m), m


def test_the_import_patterns_read_continued_lines():
    from rpr3alg.workflow.provenance import _FROM, _IMPORT, _names
    text = ("from .a import b, \\\n    c  # why\nfrom ..d import (e,\n  f as g,  # h\n)\n"
            "import rpr3alg.x, \\\n    rpr3alg.y as z\n")
    assert [(m.group(1), _names(m.group(2))) for m in _FROM.finditer(text)] == [
        (".a", ["b", "c"]), ("..d", ["e", "f"])]
    assert [_names(m.group(1)) for m in _IMPORT.finditer(text)] == [["rpr3alg.x", "rpr3alg.y"]]
